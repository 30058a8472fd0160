// The page compiled into hmps (app/web_assets.hpp): it is the current assets/web/ text (the
// generated source follows the files), and it obeys the Content-Security-Policy the server
// sends (script-src 'self'; style-src 'self'): script and style come only from /app.js and
// /app.css, never inline, or the browser would refuse to run them (SERVE.md §4.10).
#include "app/web_assets.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace hmps::serve;

namespace {

std::string file_text(const std::string& relative) {
    std::ifstream in(std::string(HMPS_SOURCE_DIR) + "/" + relative, std::ios::binary);
    REQUIRE(in);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string lower(std::string_view text) {
    std::string result(text);
    std::transform(result.begin(), result.end(), result.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return result;
}

// Every `<script` tag of the page, up to its closing '>'.
std::vector<std::string> script_tags(const std::string& page) {
    std::vector<std::string> tags;
    for (auto at = page.find("<script"); at != std::string::npos; at = page.find("<script", at + 1))
        tags.push_back(page.substr(at, page.find('>', at) - at + 1));
    return tags;
}

} // namespace

TEST_CASE("the embedded page, script and style are the files in assets/web", "[web_assets]") {
    CHECK(web_page() == file_text("assets/web/index.html"));
    CHECK(web_script() == file_text("assets/web/app.js"));
    CHECK(web_style() == file_text("assets/web/app.css"));
}

TEST_CASE("the page loads its script and style from /app.js and /app.css only", "[web_assets]") {
    const std::string page = lower(web_page());
    CHECK(page.find("<link rel=\"stylesheet\" href=\"/app.css\">") != std::string::npos);
    const auto scripts = script_tags(page);
    REQUIRE(scripts.size() == 1);
    CHECK(scripts[0].find("src=\"/app.js\"") != std::string::npos);
    // After the one script tag comes its end tag directly: no inline code inside it.
    CHECK(page.find(scripts[0] + "</script>") != std::string::npos);
}

TEST_CASE("the page has no inline style or event handler attributes", "[web_assets]") {
    const std::string page = lower(web_page());
    CHECK(page.find("<style") == std::string::npos);
    CHECK(page.find(" style=") == std::string::npos);
    CHECK(page.find("javascript:") == std::string::npos);
    // Inline handlers (onclick=, onload=, ...) are inline script under the CSP.
    for (auto at = page.find(" on"); at != std::string::npos; at = page.find(" on", at + 1)) {
        const auto end = page.find_first_not_of("abcdefghijklmnopqrstuvwxyz", at + 3);
        const bool handler = end != std::string::npos && end > at + 3 && page[end] == '=';
        INFO(page.substr(at, 20));
        CHECK_FALSE(handler);
    }
}

// The page `hmps serve` hands to a browser: its HTML, script and style, compiled into the
// binary (cmake/embed_web.cmake turns assets/web/ into a generated source), so the server has
// no web root on disk and serves nothing a client names by path (SERVE.md §4.3, §4.10).
#pragma once

#include <string_view>

namespace hmps::serve {

// assets/web/index.html, served at GET /. It loads only /app.js and /app.css: the
// Content-Security-Policy (script-src 'self'; style-src 'self') forbids inline script and style.
std::string_view web_page();
// assets/web/app.js, served at GET /app.js (text/javascript).
std::string_view web_script();
// assets/web/app.css, served at GET /app.css (text/css).
std::string_view web_style();

} // namespace hmps::serve

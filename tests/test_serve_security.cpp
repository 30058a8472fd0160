// The security checks of `hmps serve` (SERVE.md §4.10): the token, its comparison, the Host and
// Origin checks, the cookie and query parsing, and the message rate limit.
#include "app/serve_security.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace hmps::serve;

TEST_CASE("a token is 32 hex characters and different every time", "[serve][security]") {
    std::set<std::string> tokens;
    for (int i = 0; i < 20; ++i) {
        const std::string token = make_token();
        CHECK(token.size() == 32);
        CHECK(token.find_first_not_of("0123456789abcdef") == std::string::npos);
        tokens.insert(token);
    }
    CHECK(tokens.size() == 20); // 128 random bits: a repeat means the generator is broken
}

TEST_CASE("same_secret is equality, lengths included", "[serve][security]") {
    CHECK(same_secret("0123abcd", "0123abcd"));
    CHECK_FALSE(same_secret("0123abcd", "0123abce"));
    CHECK_FALSE(same_secret("0123abcd", "1123abcd"));
    CHECK_FALSE(same_secret("0123abcd", "0123abc"));
    CHECK_FALSE(same_secret("0123abc", "0123abcd"));
    CHECK_FALSE(same_secret("", "a"));
    CHECK_FALSE(same_secret("a", ""));
    CHECK(same_secret("", ""));
    // A prefix padded with the zero bytes the comparison reads beyond the end is still different.
    CHECK_FALSE(same_secret(std::string("ab\0", 3), "ab"));
}

TEST_CASE("host_allowed accepts the loopback names and the bind address with the port only",
          "[serve][security]") {
    const std::string bind = "127.0.0.1";
    CHECK(host_allowed("127.0.0.1:8765", bind, 8765));
    CHECK(host_allowed("localhost:8765", bind, 8765));
    CHECK(host_allowed("LocalHost:8765", bind, 8765));
    CHECK(host_allowed("[::1]:8765", bind, 8765));
    CHECK_FALSE(host_allowed("127.0.0.1:8766", bind, 8765));
    CHECK_FALSE(host_allowed("127.0.0.1", bind, 8765));
    CHECK_FALSE(host_allowed("", bind, 8765));
    CHECK_FALSE(host_allowed(":8765", bind, 8765));
    // DNS rebinding: the attacker's name resolves to 127.0.0.1, but the Host still says it.
    CHECK_FALSE(host_allowed("evil.example:8765", bind, 8765));
    CHECK_FALSE(host_allowed("localhost.evil.example:8765", bind, 8765));
    CHECK_FALSE(host_allowed("192.168.1.5:8765", bind, 8765));
    // Bound to one LAN address: that one too, written as the browser writes it.
    CHECK(host_allowed("192.168.1.5:8765", "192.168.1.5", 8765));
    CHECK(host_allowed("[fe80::1]:8765", "fe80::1", 8765));
    CHECK_FALSE(host_allowed("192.168.1.6:8765", "192.168.1.5", 8765));
    // Bound to every interface: any address literal, still no names.
    CHECK(host_allowed("10.0.0.7:8765", "0.0.0.0", 8765));
    CHECK(host_allowed("[2001:db8::7]:8765", "::", 8765));
    CHECK_FALSE(host_allowed("2001:db8::7:8765", "::", 8765));
    CHECK_FALSE(host_allowed("evil.example:8765", "0.0.0.0", 8765));
}

TEST_CASE("origin_allowed is exactly http:// and the request's Host", "[serve][security]") {
    CHECK(origin_allowed("http://127.0.0.1:8765", "127.0.0.1:8765"));
    CHECK(origin_allowed("http://localhost:8765", "localhost:8765"));
    CHECK_FALSE(origin_allowed("http://evil.example", "127.0.0.1:8765"));
    CHECK_FALSE(origin_allowed("https://127.0.0.1:8765", "127.0.0.1:8765"));
    CHECK_FALSE(origin_allowed("http://127.0.0.1:8765/", "127.0.0.1:8765"));
    CHECK_FALSE(origin_allowed("http://localhost:8765", "127.0.0.1:8765"));
    CHECK_FALSE(origin_allowed("null", "127.0.0.1:8765"));
    CHECK_FALSE(origin_allowed("", "127.0.0.1:8765"));
    CHECK_FALSE(origin_allowed("http://", ""));
}

TEST_CASE("cookie_value and query_value find one name among several", "[serve][security]") {
    CHECK(cookie_value("hmps_token=abc", "hmps_token") == "abc");
    CHECK(cookie_value("a=1; hmps_token=abc; b=2", "hmps_token") == "abc");
    CHECK(cookie_value("a=1;hmps_token = abc ", "hmps_token") == "abc");
    CHECK_FALSE(cookie_value("xhmps_token=abc", "hmps_token"));
    CHECK_FALSE(cookie_value("hmps_token", "hmps_token"));
    CHECK_FALSE(cookie_value("", "hmps_token"));
    CHECK(query_value("/?token=abc", "token") == "abc");
    CHECK(query_value("/ws?x=1&token=a%62c&y", "token") == "abc");
    CHECK(query_value("/ws?token=", "token") == "");
    CHECK_FALSE(query_value("/ws?tokens=abc", "token"));
    CHECK_FALSE(query_value("/ws", "token"));
    CHECK_FALSE(query_value("/ws#token=abc", "token"));
    CHECK(target_path("/download/a.csv?token=abc") == "/download/a.csv");
    CHECK(target_path("/") == "/");
}

TEST_CASE("the rate limiter allows the rate, bursts up to it, and refuses beyond",
          "[serve][security]") {
    using namespace std::chrono_literals;
    const auto start = RateLimiter::Clock::time_point{};
    RateLimiter limiter(200, start);
    int allowed = 0;
    for (int i = 0; i < 300; ++i)
        allowed += limiter.allow(start) ? 1 : 0;
    CHECK(allowed == 200);                   // a burst of the full second's budget at once
    CHECK_FALSE(limiter.allow(start + 4ms)); // 0.8 of a message regained
    CHECK(limiter.allow(start + 6ms));       // 1.2: one more
    // 100 messages a second for 10 s, below the limit, are all allowed.
    RateLimiter steady(200, start);
    int refused = 0;
    for (int i = 0; i < 1000; ++i)
        refused += steady.allow(start + i * 10ms) ? 0 : 1;
    CHECK(refused == 0);
    // 400 a second for 2 s: about the 200-a-second rate plus the first burst gets through.
    RateLimiter flooded(200, start);
    int through = 0;
    for (int i = 0; i < 800; ++i)
        through += flooded.allow(start + i * 2500us) ? 1 : 0;
    CHECK(through >= 590);
    CHECK(through <= 601);
}

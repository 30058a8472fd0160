// The security checks of `hmps serve` (SERVE.md §4.10), as pure functions: the token, its
// constant-time comparison, the Host and Origin checks against DNS rebinding and cross-site
// WebSocket hijacking, the cookie, and the per-client message rate limit.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace hmps::serve {

inline constexpr std::string_view token_cookie_name = "hmps_token";

// 32 lowercase hex characters: 128 bits from std::random_device (getrandom on Linux).
std::string make_token();

// a == b, in a time that depends only on the lengths, never on where they first differ.
bool same_secret(std::string_view a, std::string_view b);

// The Host header names this server: 127.0.0.1:P, localhost:P, [::1]:P or <bind>:P (an IPv6
// bind address in brackets), nothing else (a rebinding attacker's name never passes).
bool host_allowed(std::string_view host, const std::string& bind, int port);

// The Origin header is exactly http://<host> (host: the request's Host, checked before).
bool origin_allowed(std::string_view origin, std::string_view host);

// The value of cookie `name` in a Cookie header ("a=1; b=2"), nullopt when absent.
std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name);

// The value of query parameter `name` in a request target ("/ws?token=abc"), percent-decoded,
// nullopt when absent.
std::optional<std::string> query_value(std::string_view target, std::string_view name);

// The path of a request target without its query ("/ws?token=abc" -> "/ws").
std::string_view target_path(std::string_view target);

// A token bucket: `rate` messages a second on average, bursts of up to `rate` messages.
class RateLimiter {
  public:
    using Clock = std::chrono::steady_clock;
    explicit RateLimiter(double rate_per_second, Clock::time_point now = Clock::now());
    // Takes one message; false when the client went over the rate.
    bool allow(Clock::time_point now = Clock::now());

  private:
    double rate_;
    double tokens_;
    Clock::time_point last_;
};

} // namespace hmps::serve

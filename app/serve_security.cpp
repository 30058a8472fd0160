#include "app/serve_security.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <random>

namespace hmps::serve {

namespace {

std::string_view trim(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
        text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
        text.remove_suffix(1);
    return text;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

bool is_ip_literal(const std::string& text) {
    unsigned char address[16];
    return inet_pton(AF_INET, text.c_str(), address) == 1 ||
           inet_pton(AF_INET6, text.c_str(), address) == 1;
}

// The host part of a Host header as it is written for an address: IPv6 in brackets.
std::string host_name_for(const std::string& address) {
    return address.find(':') != std::string::npos ? "[" + address + "]" : address;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

std::string percent_decoded(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '%' && i + 2 < text.size()) {
            const int high = hex_digit(text[i + 1]), low = hex_digit(text[i + 2]);
            if (high >= 0 && low >= 0) {
                out += static_cast<char>(high * 16 + low);
                i += 2;
                continue;
            }
        }
        out += text[i] == '+' ? ' ' : text[i];
    }
    return out;
}

} // namespace

std::string make_token() {
    std::random_device device;
    static constexpr char digits[] = "0123456789abcdef";
    std::string token;
    token.reserve(32);
    for (int word = 0; word < 4; ++word) {
        const std::uint32_t bits = device();
        for (int nibble = 7; nibble >= 0; --nibble)
            token += digits[(bits >> (4 * nibble)) & 0xF];
    }
    return token;
}

bool same_secret(std::string_view a, std::string_view b) {
    // Every byte of a is compared (against 0 beyond b's end), so the time does not tell how
    // many leading characters of a guess were right.
    unsigned difference = a.size() == b.size() ? 0u : 1u;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const unsigned char other = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
        difference |= static_cast<unsigned char>(a[i]) ^ other;
    }
    return difference == 0;
}

bool host_allowed(std::string_view host, const std::string& bind, int port) {
    std::string suffix = ":";
    suffix += std::to_string(port);
    if (host.size() <= suffix.size() || host.substr(host.size() - suffix.size()) != suffix)
        return false;
    const std::string_view name = host.substr(0, host.size() - suffix.size());
    if (name == "127.0.0.1" || equal_ignoring_case(name, "localhost") || name == "[::1]")
        return true;
    if (name == host_name_for(bind)) return true;
    // Bound to every interface, the page is reached by one of the machine's addresses, which
    // hmps does not list; an address literal is safe to accept, because DNS rebinding needs a
    // name the attacker controls.
    if (bind == "0.0.0.0" || bind == "::") {
        std::string literal(name);
        if (literal.size() >= 2 && literal.front() == '[' && literal.back() == ']')
            literal = literal.substr(1, literal.size() - 2);
        else if (literal.find(':') != std::string::npos)
            return false; // an IPv6 address must be in brackets
        return is_ip_literal(literal);
    }
    return false;
}

bool origin_allowed(std::string_view origin, std::string_view host) {
    static constexpr std::string_view scheme = "http://";
    return !host.empty() && origin.size() == scheme.size() + host.size() &&
           origin.substr(0, scheme.size()) == scheme && origin.substr(scheme.size()) == host;
}

std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name) {
    while (!cookie_header.empty()) {
        const auto end = cookie_header.find(';');
        const std::string_view pair = trim(cookie_header.substr(0, end));
        const auto equals = pair.find('=');
        if (equals != std::string_view::npos && trim(pair.substr(0, equals)) == name)
            return std::string(trim(pair.substr(equals + 1)));
        if (end == std::string_view::npos) break;
        cookie_header.remove_prefix(end + 1);
    }
    return std::nullopt;
}

std::optional<std::string> query_value(std::string_view target, std::string_view name) {
    const auto question = target.find('?');
    if (question == std::string_view::npos) return std::nullopt;
    std::string_view query = target.substr(question + 1);
    const auto fragment = query.find('#');
    if (fragment != std::string_view::npos) query = query.substr(0, fragment);
    while (!query.empty()) {
        const auto end = query.find('&');
        const std::string_view pair = query.substr(0, end);
        const auto equals = pair.find('=');
        if (percent_decoded(pair.substr(0, equals)) == name)
            return equals == std::string_view::npos ? std::string()
                                                    : percent_decoded(pair.substr(equals + 1));
        if (end == std::string_view::npos) break;
        query.remove_prefix(end + 1);
    }
    return std::nullopt;
}

std::string_view target_path(std::string_view target) {
    return target.substr(0, std::min(target.find('?'), target.find('#')));
}

RateLimiter::RateLimiter(double rate_per_second, Clock::time_point now)
    : rate_(rate_per_second), tokens_(rate_per_second), last_(now) {}

bool RateLimiter::allow(Clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - last_).count();
    if (elapsed > 0) {
        tokens_ = std::min(rate_, tokens_ + elapsed * rate_);
        last_ = now;
    }
    if (tokens_ < 1) return false;
    tokens_ -= 1;
    return true;
}

} // namespace hmps::serve

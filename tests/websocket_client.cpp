// The second (and last) translation unit with Boost.Beast: the tests' and the benchmark's client.
// <utility> first: Boost 1.74's Asio needs std::exchange under C++20 without including it.
#include <utility>

#include "tests/websocket_client.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace hmps::test {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

template <typename Fields> std::map<std::string, std::string> header_map(const Fields& fields) {
    std::map<std::string, std::string> out;
    for (const auto& field : fields)
        out[lowercase(std::string(field.name_string()))] = std::string(field.value());
    return out;
}

beast::string_view beast_view(const std::string& text) {
    return {text.data(), text.size()};
}

} // namespace

std::string HttpResponse::header(const std::string& lowercase_name) const {
    const auto found = headers.find(lowercase_name);
    return found == headers.end() ? std::string() : found->second;
}

HttpResponse http_request(const std::string& address, int port, const std::string& method,
                          const std::string& target, const std::string& host,
                          const Headers& headers) {
    asio::io_context context;
    beast::tcp_stream stream(context);
    stream.expires_after(std::chrono::seconds(10));
    stream.connect(
        tcp::endpoint(asio::ip::make_address(address), static_cast<unsigned short>(port)));
    http::request<http::string_body> request{http::string_to_verb(beast_view(method)),
                                             beast_view(target), 11};
    request.set(http::field::host, beast_view(host));
    for (const auto& [name, value] : headers)
        request.set(beast_view(name), beast_view(value));
    request.keep_alive(false);
    http::write(stream, request);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(256 * 1024 * 1024);
    http::read(stream, buffer, parser);
    const auto& response = parser.get();
    HttpResponse out;
    out.status = static_cast<int>(response.result_int());
    out.headers = header_map(response);
    out.body = response.body();
    beast::error_code ignored;
    stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
    return out;
}

struct WebSocketClient::Impl {
    asio::io_context context;
    std::optional<websocket::stream<beast::tcp_stream>> socket;
    beast::flat_buffer buffer;
    bool reading = false; // a read is pending
    bool read_done = false;
    beast::error_code read_error;
    bool is_closed = true;

    // Runs the context until `done` or the deadline; false at the deadline.
    template <typename Done> bool run_until(Done done, std::chrono::milliseconds timeout) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        while (!done()) {
            const auto now = std::chrono::steady_clock::now();
            if (now >= deadline) return false;
            if (context.stopped()) context.restart();
            context.run_one_for(deadline - now);
        }
        return true;
    }
};

WebSocketClient::WebSocketClient() : impl_(std::make_unique<Impl>()) {}

WebSocketClient::~WebSocketClient() {
    close();
}

int WebSocketClient::connect(const std::string& address, int port, const WebSocketOptions& options,
                             HttpResponse* response) {
    Impl& impl = *impl_;
    impl.socket.emplace(impl.context);
    auto& lowest = beast::get_lowest_layer(*impl.socket);
    beast::error_code error;
    lowest.expires_after(std::chrono::seconds(10));
    lowest.connect(
        tcp::endpoint(asio::ip::make_address(address), static_cast<unsigned short>(port)), error);
    if (error) return 0;
    lowest.socket().set_option(tcp::no_delay(true), error);
    impl.socket->set_option(
        websocket::stream_base::decorator([options](websocket::request_type& request) {
            if (!options.origin.empty())
                request.set(http::field::origin, beast_view(options.origin));
            if (!options.cookie.empty())
                request.set(http::field::cookie, beast_view(options.cookie));
            if (!options.subprotocol.empty())
                request.set(http::field::sec_websocket_protocol, beast_view(options.subprotocol));
        }));
    impl.socket->read_message_max(64 * 1024 * 1024);
    // The asynchronous handshake: Beast 1.74's synchronous one leaves the response empty
    // when the server declines the upgrade, and the refusal's status is what tests look at.
    websocket::response_type answer;
    bool done = false;
    impl.socket->async_handshake(answer, beast_view(options.host), beast_view(options.target),
                                 [&](beast::error_code handshake_error) {
                                     error = handshake_error;
                                     done = true;
                                 });
    impl.run_until([&] { return done; }, std::chrono::seconds(10));
    lowest.expires_never();
    if (response) {
        response->status = static_cast<int>(answer.result_int());
        response->headers = header_map(answer);
        response->body = answer.body();
    }
    if (error) {
        lowest.close();
        return answer.result_int() == 0 ? 0 : static_cast<int>(answer.result_int());
    }
    impl.is_closed = false;
    return static_cast<int>(answer.result_int());
}

std::optional<WebSocketClient::Message> WebSocketClient::read(std::chrono::milliseconds timeout) {
    Impl& impl = *impl_;
    if (impl.is_closed) return std::nullopt;
    if (!impl.reading) {
        impl.reading = true;
        impl.read_done = false;
        impl.socket->async_read(impl.buffer, [&impl](beast::error_code error, std::size_t) {
            impl.read_error = error;
            impl.read_done = true;
        });
    }
    if (!impl.run_until([&] { return impl.read_done; }, timeout)) return std::nullopt;
    impl.reading = false;
    if (impl.read_error) {
        impl.is_closed = true;
        return std::nullopt;
    }
    Message message{impl.socket->got_binary(), beast::buffers_to_string(impl.buffer.data())};
    impl.buffer.consume(impl.buffer.size());
    return message;
}

void WebSocketClient::send_text(const std::string& text) {
    Impl& impl = *impl_;
    if (impl.is_closed) throw std::runtime_error("send on a closed WebSocket");
    impl.socket->text(true);
    bool done = false;
    beast::error_code write_error;
    impl.socket->async_write(asio::buffer(text), [&](beast::error_code error, std::size_t) {
        write_error = error;
        done = true;
    });
    if (!impl.run_until([&] { return done; }, std::chrono::seconds(10)) || write_error) {
        impl.is_closed = true;
        throw std::runtime_error("WebSocket write failed: " + write_error.message());
    }
}

bool WebSocketClient::closed() const {
    return impl_->is_closed;
}

void WebSocketClient::close() {
    Impl& impl = *impl_;
    if (!impl.socket) return;
    beast::error_code ignored;
    beast::get_lowest_layer(*impl.socket).socket().close(ignored);
    impl.is_closed = true;
    // Let a pending read complete (aborted) before the stream goes.
    if (impl.reading) impl.run_until([&] { return impl.read_done; }, std::chrono::seconds(1));
    impl.reading = false;
    impl.socket.reset();
}

ServerUrl parse_server_url(const std::string& url) {
    static const std::string scheme = "http://";
    if (url.compare(0, scheme.size(), scheme) != 0)
        throw std::runtime_error(url + ": expected http://HOST:PORT/?token=T");
    const auto slash = url.find('/', scheme.size());
    const std::string authority = url.substr(scheme.size(), slash - scheme.size());
    const auto colon = authority.rfind(':');
    if (colon == std::string::npos) throw std::runtime_error(url + ": no port");
    ServerUrl out;
    out.address = authority.substr(0, colon);
    if (out.address.size() >= 2 && out.address.front() == '[')
        out.address = out.address.substr(1, out.address.size() - 2);
    out.port = std::stoi(authority.substr(colon + 1));
    const auto token = url.find("token=");
    if (token != std::string::npos)
        out.token = url.substr(token + 6, url.find('&', token) - token - 6);
    return out;
}

} // namespace hmps::test

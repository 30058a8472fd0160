// Flow control of one client (SERVE.md §4.9), driven as the server drives it: offer, next(),
// write_done(), acknowledge. The "socket" is the list of what next() hands out.
#include "app/client_flow.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

using namespace hmps::serve;

namespace {

std::shared_ptr<const std::string> frame_bytes(std::uint32_t number) {
    return std::make_shared<const std::string>("frame " + std::to_string(number));
}

// Writes everything the flow lets out now (each write completing at once); returns it.
std::vector<ClientFlow::Outgoing> drain(ClientFlow& flow) {
    std::vector<ClientFlow::Outgoing> written;
    for (auto out = flow.next(); out.data; out = flow.next()) {
        written.push_back(out);
        flow.write_done();
    }
    return written;
}

} // namespace

TEST_CASE("at most in_flight frames go out until an ack frees them", "[serve][flow]") {
    ClientFlow flow;
    CHECK(flow.in_flight_limit() == 2);
    CHECK(flow.can_take_frame());
    flow.offer_frame(frame_bytes(1), 1);
    REQUIRE(drain(flow).size() == 1);
    flow.offer_frame(frame_bytes(2), 2);
    REQUIRE(drain(flow).size() == 1);
    CHECK(flow.frames_in_flight() == 2);
    CHECK_FALSE(flow.can_take_frame());
    flow.offer_frame(frame_bytes(3), 3);
    CHECK(drain(flow).empty()); // the third waits
    CHECK(flow.frame_waiting());
    flow.acknowledge(1);
    const auto written = drain(flow);
    REQUIRE(written.size() == 1);
    CHECK(written[0].binary);
    CHECK(written[0].frame == 3);
    CHECK(*written[0].data == "frame 3");
    CHECK(flow.frames_in_flight() == 2);
}

TEST_CASE("the newest frame replaces an unsent one", "[serve][flow]") {
    ClientFlow flow;
    for (std::uint32_t n = 1; n <= 2; ++n) {
        flow.offer_frame(frame_bytes(n), n);
        drain(flow);
    }
    for (std::uint32_t n = 3; n <= 9; ++n)
        flow.offer_frame(frame_bytes(n), n);
    CHECK_FALSE(flow.can_take_frame());
    flow.acknowledge(2);
    const auto written = drain(flow);
    REQUIRE(written.size() == 1); // frames 3..8 were never sent
    CHECK(written[0].frame == 9);
    CHECK(*written[0].data == "frame 9");
    CHECK_FALSE(flow.frame_waiting());
    CHECK(flow.can_take_frame()); // 9 in flight, room for one more
}

TEST_CASE("an ack frees its frame and every older one, never a newer one", "[serve][flow]") {
    ClientFlow flow(4);
    for (std::uint32_t n = 10; n <= 13; ++n) {
        flow.offer_frame(frame_bytes(n), n);
        drain(flow);
    }
    CHECK(flow.frames_in_flight() == 4);
    flow.acknowledge(5); // older than anything in flight: frees nothing
    CHECK(flow.frames_in_flight() == 4);
    flow.acknowledge(12);
    CHECK(flow.frames_in_flight() == 1);
    flow.acknowledge(12); // a repeat changes nothing
    CHECK(flow.frames_in_flight() == 1);
    flow.acknowledge(13);
    CHECK(flow.frames_in_flight() == 0);
}

TEST_CASE("a stalled client gets exactly in_flight frames and nothing more", "[serve][flow]") {
    for (const int limit : {1, 2, 3, 4}) {
        ClientFlow stalled(limit);
        ClientFlow acking(limit);
        int sent_to_stalled = 0, sent_to_acking = 0;
        for (std::uint32_t n = 1; n <= 100; ++n) {
            stalled.offer_frame(frame_bytes(n), n);
            acking.offer_frame(frame_bytes(n), n);
            sent_to_stalled += static_cast<int>(drain(stalled).size());
            for (const auto& out : drain(acking)) {
                ++sent_to_acking;
                acking.acknowledge(out.frame);
            }
        }
        CHECK(sent_to_stalled == limit);
        CHECK(sent_to_acking == 100);
        CHECK_FALSE(stalled.can_take_frame());
    }
}

TEST_CASE("texts go before frames, one write at a time", "[serve][flow]") {
    ClientFlow flow;
    flow.offer_frame(frame_bytes(1), 1);
    REQUIRE(flow.offer_text("hello", false));
    auto first = flow.next();
    REQUIRE(first.data);
    CHECK_FALSE(first.binary);
    CHECK(*first.data == "hello");
    CHECK(flow.writing());
    CHECK_FALSE(flow.next().data); // the hello is still being written
    REQUIRE(flow.offer_text("outputs", false));
    flow.write_done();
    CHECK(*flow.next().data == "outputs");
    flow.write_done();
    const auto frame = flow.next();
    REQUIRE(frame.data);
    CHECK(frame.binary);
    CHECK(flow.frames_in_flight() == 1); // in flight from the start of its write
    flow.write_done();
    CHECK_FALSE(flow.next().data);
}

TEST_CASE("a newer status replaces an unsent one in its place; the text queue is bounded",
          "[serve][flow]") {
    ClientFlow flow(2, 4);
    REQUIRE(flow.offer_text("status 1", true));
    REQUIRE(flow.offer_text("error", false));
    REQUIRE(flow.offer_text("status 2", true));
    CHECK(flow.texts_waiting() == 2);
    std::vector<std::string> order;
    for (const auto& out : drain(flow))
        order.push_back(*out.data);
    CHECK(order == std::vector<std::string>{"status 2", "error"});
    // A status being written is no longer replaceable: the next one queues behind it.
    REQUIRE(flow.offer_text("status 3", true));
    const auto writing = flow.next();
    REQUIRE(flow.offer_text("status 4", true));
    CHECK(*writing.data == "status 3");
    flow.write_done();
    CHECK(*flow.next().data == "status 4");
    flow.write_done();

    for (int i = 0; i < 4; ++i)
        REQUIRE(flow.offer_text("text " + std::to_string(i), false));
    CHECK_FALSE(flow.offer_text("one too many", false));
    CHECK(flow.texts_waiting() == 4);
}

TEST_CASE("the in-flight limit is 1..4 and a lower one holds frames already out", "[serve][flow]") {
    CHECK_THROWS_AS(ClientFlow(0), std::invalid_argument);
    CHECK_THROWS_AS(ClientFlow(5), std::invalid_argument);
    ClientFlow flow(3);
    for (std::uint32_t n = 1; n <= 3; ++n) {
        flow.offer_frame(frame_bytes(n), n);
        drain(flow);
    }
    flow.set_in_flight_limit(1);
    flow.acknowledge(1);
    flow.offer_frame(frame_bytes(4), 4);
    CHECK(drain(flow).empty()); // 2 still in flight against a limit of 1
    flow.acknowledge(3);
    CHECK(drain(flow).size() == 1);
    CHECK_THROWS_AS(flow.set_in_flight_limit(5), std::invalid_argument);
}

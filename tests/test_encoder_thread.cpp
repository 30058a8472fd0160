// The encoder thread: order, bounded queue, the first error stops it and reaches the caller.
#include "app/encoder_thread.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <vector>

using namespace hmps;

TEST_CASE("tasks run in submission order and finish() waits for all of them", "[encoder]") {
    std::vector<int> order;
    EncoderThread encoder(2);
    for (int i = 0; i < 20; ++i)
        encoder.submit([&order, i] {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            order.push_back(i);
        });
    encoder.finish();
    REQUIRE(order.size() == 20);
    for (int i = 0; i < 20; ++i)
        CHECK(order[i] == i);
}

TEST_CASE("submit() blocks while the queue is full", "[encoder]") {
    std::atomic<int> started = 0;
    std::atomic<bool> release = false;
    EncoderThread encoder(1);
    const auto blocked_task = [&] {
        ++started;
        while (!release)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
    };
    encoder.submit(blocked_task); // running
    while (started == 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    encoder.submit(blocked_task); // waiting: the queue is full
    std::atomic<bool> third_submitted = false;
    std::thread submitter([&] {
        encoder.submit([] {});
        third_submitted = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK_FALSE(third_submitted);
    release = true;
    submitter.join();
    CHECK(third_submitted);
    encoder.finish();
    CHECK(started == 2);
}

TEST_CASE("the first error stops the tasks and is rethrown to the caller", "[encoder]") {
    std::atomic<int> ran = 0;
    EncoderThread encoder(8);
    encoder.submit([&] { ++ran; });
    encoder.submit([] { throw std::runtime_error("disk full"); });
    for (int i = 0; i < 5; ++i) {
        try {
            encoder.submit([&] { ++ran; });
        } catch (const std::runtime_error&) {
            break; // the failure may surface at any later submit
        }
    }
    CHECK_THROWS_WITH(encoder.finish(), "disk full");
    CHECK(ran == 1); // the tasks after the failing one were dropped
}

TEST_CASE("destroying an unfinished encoder drops the waiting tasks", "[encoder]") {
    std::atomic<int> ran = 0;
    {
        EncoderThread encoder(4);
        for (int i = 0; i < 4; ++i)
            encoder.submit([&] {
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
                ++ran;
            });
    }
    CHECK(ran < 4);
}

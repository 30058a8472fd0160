// Frame times: every time_scale / fps simulated seconds from t = 0 through the end time.
#include "app/frame_schedule.hpp"

#include <catch2/catch.hpp>

using namespace hmps;

TEST_CASE("a movie takes a frame every time_scale / fps seconds, first and last included",
          "[frames]") {
    const FrameSchedule one_to_one = movie_frames(20.0, 30.0, 1.0);
    CHECK(one_to_one.count == 601); // 20 s of movie, and the frame at t = 0
    CHECK(one_to_one.interval == Approx(1.0 / 30.0));
    CHECK(one_to_one.time(600) == Approx(20.0));
    // 10 s of simulation in 2 s of movie.
    const FrameSchedule faster = movie_frames(10.0, 30.0, 5.0);
    CHECK(faster.count == 61);
    CHECK(faster.time(1) == Approx(1.0 / 6.0));
}

TEST_CASE("an end time within round-off of a frame time keeps that frame", "[frames]") {
    CHECK(every(0.1, 0.3).count == 4); // 0.3 / 0.1 = 2.9999999999999996
    CHECK(every(0.1, 0.35).count == 4);
    CHECK(every(1.0, 0.5).count == 1); // only t = 0
}

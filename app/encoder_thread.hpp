// One background thread that runs tasks in the order they were submitted: PNG encoding and
// file writes, or the pipe to ffmpeg, so the main thread (which holds the GL context) goes on
// stepping and drawing while a frame is encoded. At most `depth` tasks wait; submit() blocks
// beyond that, so a slow encoder slows the run down instead of filling memory with frames.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace hmps {

class EncoderThread {
  public:
    explicit EncoderThread(std::size_t depth = 4);
    // Without finish(), drops the tasks still waiting (the run is being abandoned).
    ~EncoderThread();
    EncoderThread(const EncoderThread&) = delete;
    EncoderThread& operator=(const EncoderThread&) = delete;

    // Queues a task. Rethrows the first exception a task threw; after one, no further task
    // runs, since a frame sequence with a hole in it is no use.
    void submit(std::function<void()> task);
    // Waits until every queued task has run, stops the thread and rethrows the first
    // exception a task threw.
    void finish();

  private:
    void work();
    void rethrow_failure(); // with the mutex held

    const std::size_t depth_;
    std::mutex mutex_;
    std::condition_variable task_ready_, space_free_, idle_;
    std::deque<std::function<void()>> tasks_;
    bool busy_ = false;
    bool stopping_ = false;
    std::exception_ptr failure_;
    std::thread thread_;
};

} // namespace hmps

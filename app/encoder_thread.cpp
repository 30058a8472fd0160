#include "encoder_thread.hpp"

namespace hmps {

EncoderThread::EncoderThread(std::size_t depth)
    : depth_(depth == 0 ? 1 : depth), thread_([this] { work(); }) {}

EncoderThread::~EncoderThread() {
    {
        std::lock_guard lock(mutex_);
        tasks_.clear();
        stopping_ = true;
    }
    task_ready_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void EncoderThread::rethrow_failure() {
    if (failure_) std::rethrow_exception(failure_);
}

void EncoderThread::submit(std::function<void()> task) {
    std::unique_lock lock(mutex_);
    space_free_.wait(lock, [&] { return tasks_.size() < depth_ || failure_; });
    rethrow_failure();
    tasks_.push_back(std::move(task));
    task_ready_.notify_one();
}

void EncoderThread::finish() {
    {
        std::unique_lock lock(mutex_);
        idle_.wait(lock, [&] { return (tasks_.empty() && !busy_) || failure_; });
        stopping_ = true;
    }
    task_ready_.notify_all();
    if (thread_.joinable()) thread_.join();
    std::lock_guard lock(mutex_);
    rethrow_failure();
}

void EncoderThread::work() {
    std::unique_lock lock(mutex_);
    while (true) {
        task_ready_.wait(lock, [&] { return !tasks_.empty() || stopping_; });
        if (tasks_.empty()) return; // stopping, nothing left
        std::function<void()> task = std::move(tasks_.front());
        tasks_.pop_front();
        busy_ = true;
        space_free_.notify_one();
        lock.unlock();
        std::exception_ptr failure;
        try {
            task();
        } catch (...) {
            failure = std::current_exception();
        }
        lock.lock();
        busy_ = false;
        if (failure && !failure_) {
            failure_ = failure;
            tasks_.clear();
        }
        // Wake a submitter blocked on a full queue too, so it sees the failure.
        space_free_.notify_all();
        idle_.notify_all();
    }
}

} // namespace hmps

#pragma once
// One thread that runs one job at a time for its owner (stereo_head.cc: the second OSMesa
// context lives on it, since a context is used by the thread that made it current). Start()
// hands a job over, Wait() blocks until it has run and rethrows what it threw.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace heed::sim {

class Worker final {
 public:
  Worker() : thread_([this] { Serve(); }) {}
  ~Worker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  /// Hands `job` to the thread; the previous job must have been waited for.
  void Start(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = std::move(job);
      pending_ = true;
    }
    wake_.notify_all();
  }
  /// Blocks until the job has run; rethrows its exception. Returns at once when idle.
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !pending_ && !running_; });
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }
  /// Wait() that keeps the exception to itself (for unwinding paths).
  void WaitQuietly() noexcept {
    try {
      Wait();
    } catch (...) {
    }
  }

 private:
  void Serve() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return pending_ || quit_; });
      if (!pending_) return;  // quit with nothing left to do
      std::function<void()> job = std::move(job_);
      pending_ = false;
      running_ = true;
      lock.unlock();
      std::exception_ptr error;
      try {
        job();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      error_ = error;
      running_ = false;
      done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> job_;
  bool pending_ = false, running_ = false, quit_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace heed::sim

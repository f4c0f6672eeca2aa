#include "mapping_worker.h"

#include <algorithm>
#include <utility>

namespace pgff::pipeline {

MappingWorker::MappingWorker(Consumer consume, bool threaded, std::size_t queue_frames)
    : consume_(std::move(consume)), queue_frames_(std::max<std::size_t>(1, queue_frames)) {
  if (threaded) thread_ = std::thread([this] { Run(); });
}

MappingWorker::~MappingWorker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void MappingWorker::RethrowOnce(std::unique_lock<std::mutex>& lock) {
  if (!error_ || error_reported_) return;
  error_reported_ = true;
  const std::exception_ptr error = error_;
  lock.unlock();
  std::rethrow_exception(error);
}

void MappingWorker::Push(LioFrameOutput out) {
  std::unique_lock<std::mutex> lock(mutex_);
  RethrowOnce(lock);
  if (error_) return;  // reported already: the session stopped at the frame that failed
  if (!thread_.joinable()) {
    lock.unlock();
    try {
      std::vector<LoopEvent> events = consume_(out);
      lock.lock();
      committed_.insert(committed_.end(), events.begin(), events.end());
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      error_reported_ = true;
      throw;
    }
    return;
  }
  changed_.wait(lock, [&] { return queue_.size() < queue_frames_ || error_; });
  RethrowOnce(lock);
  if (error_) return;
  queue_.push_back(std::move(out));
  changed_.notify_all();
}

void MappingWorker::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && !busy_) || error_; });
  RethrowOnce(lock);
}

std::vector<LoopEvent> MappingWorker::TakeCommitted() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(committed_, {});
}

void MappingWorker::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return !queue_.empty() || stop_; });
    if (stop_ || error_) return;
    LioFrameOutput out = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    changed_.notify_all();  // room in the queue
    lock.unlock();
    std::vector<LoopEvent> events;
    std::exception_ptr error;
    try {
      events = consume_(out);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    committed_.insert(committed_.end(), events.begin(), events.end());
    if (error) {
      error_ = error;
      queue_.clear();
    }
    changed_.notify_all();
    if (error_) return;
  }
}

}  // namespace pgff::pipeline

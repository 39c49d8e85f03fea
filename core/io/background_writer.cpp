#include "core/io/background_writer.h"

#include "core/io/atomic_file.h"

namespace silo::io {

Background_writer::Background_writer(std::size_t max_pending)
    : max_pending_(max_pending > 0 ? max_pending : 1), thread_([this] { run(); }) {}

Background_writer::~Background_writer() {
  {
    std::unique_lock lock(mutex_);
    closing_ = true;
  }
  work_.notify_all();
  thread_.join();  // run() writes what is queued before it returns
}

void Background_writer::write(std::filesystem::path path, std::string content) {
  std::unique_lock lock(mutex_);
  room_.wait(lock, [&] { return error_ || queue_.size() < max_pending_; });
  if (error_) std::rethrow_exception(error_);
  queue_.emplace_back(std::move(path), std::move(content));
  ++queued_;
  lock.unlock();
  work_.notify_one();
}

void Background_writer::flush() {
  std::unique_lock lock(mutex_);
  room_.wait(lock, [&] { return queue_.empty() && !writing_; });
  if (error_) std::rethrow_exception(error_);
}

std::uint64_t Background_writer::queued() {
  std::lock_guard lock(mutex_);
  return queued_;
}

std::uint64_t Background_writer::written() {
  std::lock_guard lock(mutex_);
  return written_;
}

std::exception_ptr Background_writer::failure() {
  std::lock_guard lock(mutex_);
  return error_;
}

void Background_writer::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    work_.wait(lock, [&] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) return;  // closing, nothing left
    auto [path, content] = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    std::exception_ptr failed;
    try {
      write_file_atomically(path, content);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    writing_ = false;
    if (!failed) ++written_;
    if (failed && !error_) {
      error_ = failed;
      queue_.clear();  // nothing after a failed file is written
    }
    room_.notify_all();
  }
}

}  // namespace silo::io

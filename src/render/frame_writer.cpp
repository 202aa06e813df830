#include "render/frame_writer.h"

#include "core/error.h"

namespace speechface::render {

FrameWriter::FrameWriter(int threads, size_t max_queued) : max_queued_(std::max<size_t>(max_queued, 1)) {
  for (int i = 0; i < std::max(threads, 1); ++i) workers_.emplace_back([this] { work(); });
}

FrameWriter::~FrameWriter() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void FrameWriter::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void FrameWriter::submit(std::filesystem::path path, Image image, ExrOptions options) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < max_queued_ || error_; });
  rethrow_locked();
  queue_.push_back({std::move(path), std::move(image), std::move(options)});
  changed_.notify_all();
}

void FrameWriter::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && in_flight_ == 0) || error_; });
  rethrow_locked();
}

size_t FrameWriter::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

std::vector<float> FrameWriter::recycled_pixels() {
  std::lock_guard lock(mutex_);
  if (recycled_.empty()) return {};
  std::vector<float> out = std::move(recycled_.back());
  recycled_.pop_back();
  return out;
}

void FrameWriter::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping and drained
      job = std::move(queue_.front());
      queue_.pop_front();
      ++in_flight_;
    }
    changed_.notify_all();
    try {
      write_exr(job.path, job.image, job.options);
      std::lock_guard lock(mutex_);
      ++written_;
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      --in_flight_;
      // Kept for reuse, at most one per frame that can be in flight at once.
      if (recycled_.size() < max_queued_ + workers_.size()) recycled_.push_back(std::move(job.image.pixels));
    }
    changed_.notify_all();
  }
}

}  // namespace speechface::render

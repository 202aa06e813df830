// EXR encoding off the render thread: a bounded queue and worker threads, so the GPU
// renders frame n+1 while frame n is compressed (wall time ~ max(render, write)).
// A full queue blocks submit(), which bounds memory on long renders.
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "render/exr.h"

namespace speechface::render {

class FrameWriter {
 public:
  FrameWriter(int threads, size_t max_queued);
  ~FrameWriter();  // waits for queued frames; errors there are lost, so call finish()
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues a frame; rethrows the first error a worker met.
  void submit(std::filesystem::path path, Image image, ExrOptions options);
  // Waits until every queued frame is on disk; rethrows the first error.
  void finish();
  size_t written() const;
  // The pixel storage of a frame already on disk, for the next frame to reuse (empty when
  // none is free). Fresh tens of megabytes a frame cost more in page faults than the copy.
  std::vector<float> recycled_pixels();

 private:
  struct Job {
    std::filesystem::path path;
    Image image;
    ExrOptions options;
  };
  void work();
  void rethrow_locked();

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  size_t max_queued_, in_flight_ = 0, written_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::vector<std::vector<float>> recycled_;
  std::vector<std::thread> workers_;
};


}  // namespace speechface::render

// Progress for long jobs: a redrawn bar with count, rate and ETA on a terminal, plain
// lines (one per step, or every `every` steps) when stderr is not a terminal (CI, logs).
#pragma once
#include <chrono>
#include <string>

namespace speechface {

class Progress {
 public:
  Progress(std::string label, size_t total, std::string unit = "frames");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(size_t steps = 1, const std::string& note = "");
  void finish();  // prints the final line once (also done by the destructor)

 private:
  void print(const std::string& note);
  std::string label_, unit_;
  size_t total_, done_ = 0;
  bool tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace speechface

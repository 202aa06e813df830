// Progress for long jobs: a redrawn bar with count, rate and ETA on a terminal, plain
// lines (one per step, or every `every` steps) when stderr is not a terminal (CI, logs).
#pragma once
#include <chrono>
#include <optional>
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

// A job that reports (stage, done, total) as it goes, such as face eval's train list and
// then its test list: each stage gets its own bar, "LABEL: STAGE" ("LABEL" for the stage ""),
// begun at the stage's first report, which brings its total.
class StagedProgress {
 public:
  StagedProgress(std::string label, std::string unit) : label_(std::move(label)), unit_(std::move(unit)) {}
  void advance(const std::string& stage, size_t total);  // one step of `stage`
  void finish() {
    if (bar_) bar_->finish();
  }

 private:
  std::string label_, unit_, stage_;
  std::optional<Progress> bar_;
};

}  // namespace speechface

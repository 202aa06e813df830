#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace speechface {

Progress::Progress(std::string label, size_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::advance(size_t steps, const std::string& note) {
  done_ += steps;
  print(note);
}

void Progress::print(const std::string& note) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? static_cast<double>(done_) / seconds : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : 0.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %zu/%zu %s  %.2f/s  ETA %.0fs %s\033[K", label_.c_str(), bar.c_str(), done_,
                 total_, unit_.c_str(), rate, eta, note.c_str());
  } else {
    std::fprintf(stderr, "%s: %zu/%zu %s, %.2f/s, ETA %.0fs%s%s\n", label_.c_str(), done_, total_, unit_.c_str(),
                 rate, eta, note.empty() ? "" : ", ", note.c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (tty_ && done_ > 0) std::fprintf(stderr, "\n");
}

void StagedProgress::advance(const std::string& stage, size_t total) {
  if (!bar_ || stage != stage_) {
    if (bar_) bar_->finish();
    bar_.emplace(stage.empty() ? label_ : label_ + ": " + stage, total, unit_);
    stage_ = stage;
  }
  bar_->advance();
}

}  // namespace speechface

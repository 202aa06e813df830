#include "markers/gaps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace speechface::markers {
namespace {

// One marker moving on a smooth path sampled at 100 Hz.
MarkerData moving_marker(int frames, double hz) {
  MarkerData data;
  data.labels = {"lip"};
  data.rate = 100;
  data.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / data.rate;
    data.at(f, 0) = {10 * std::sin(2 * std::numbers::pi * hz * t), 3.0 * f, 5 * std::cos(2 * std::numbers::pi * hz * t)};
  }
  return data;
}

TEST(Gaps, FindsEveryRunOfMissingFrames) {
  MarkerData data = moving_marker(20, 2);
  for (int f : {0, 1, 7, 8, 9, 19}) data.at(f, 0) = gap_position();
  const std::vector<Gap> gaps = find_gaps(data);
  ASSERT_EQ(gaps.size(), 3u);
  EXPECT_EQ(gaps[0].start, 0);
  EXPECT_EQ(gaps[0].length, 2);
  EXPECT_TRUE(gaps[0].at_edge);
  EXPECT_EQ(gaps[1].start, 7);
  EXPECT_EQ(gaps[1].length, 3);
  EXPECT_FALSE(gaps[1].at_edge);
  EXPECT_TRUE(gaps[2].at_edge);
}

TEST(Gaps, FillsShortGapsSmoothlyAndReportsLongOnes) {
  const MarkerData truth = moving_marker(200, 3);
  MarkerData data = truth;
  for (int f = 50; f < 55; ++f) data.at(f, 0) = gap_position();    // 5 frames: filled
  for (int f = 100; f < 130; ++f) data.at(f, 0) = gap_position();  // 30 frames: too long
  for (int f = 0; f < 3; ++f) data.at(f, 0) = gap_position();      // at the start: nothing before

  const GapReport report = fill_gaps(data, 10);
  EXPECT_EQ(report.filled_gaps, 1);
  EXPECT_EQ(report.filled_frames, 5);
  ASSERT_EQ(report.unfilled.size(), 2u);
  EXPECT_EQ(report.unfilled[0].start, 0);
  EXPECT_TRUE(report.unfilled[0].at_edge);
  EXPECT_EQ(report.unfilled[1].start, 100);
  EXPECT_EQ(report.unfilled[1].length, 30);
  EXPECT_FALSE(data.valid(115, 0));
  EXPECT_FALSE(data.valid(1, 0));

  // The cubic follows the curve far better than the straight line between the ends.
  double cubic_error = 0;
  double line_error = 0;
  for (int f = 50; f < 55; ++f) {
    const double t = (f - 49) / 6.0;
    const Eigen::Vector3d line = (1 - t) * truth.at(49, 0) + t * truth.at(55, 0);
    cubic_error = std::max(cubic_error, (data.at(f, 0) - truth.at(f, 0)).norm());
    line_error = std::max(line_error, (line - truth.at(f, 0)).norm());
  }
  EXPECT_LT(cubic_error, 0.1) << "linear: " << line_error;  // mm, on a 10 mm, 3 Hz movement
  EXPECT_LT(cubic_error, line_error / 3);
}

TEST(Gaps, ReproducesUniformMotionExactly) {
  MarkerData data;
  data.labels = {"a"};
  data.rate = 50;
  data.resize(12);
  for (int f = 0; f < 12; ++f) data.at(f, 0) = {1.5 * f, -2.0 * f, 7.0};
  const MarkerData truth = data;
  data.at(4, 0) = data.at(5, 0) = data.at(6, 0) = gap_position();
  fill_gaps(data, 3);
  for (int f = 4; f < 7; ++f) EXPECT_LT((data.at(f, 0) - truth.at(f, 0)).norm(), 1e-12) << f;
}

}  // namespace
}  // namespace speechface::markers

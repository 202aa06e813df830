#include "face/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace speechface::face {
namespace {

Eigen::MatrixXd sine(double hz, double rate, int frames, double phase = 0.3) {
  Eigen::MatrixXd m(frames, 1);
  for (int i = 0; i < frames; ++i) m(i, 0) = std::sin(2 * std::numbers::pi * hz * i / rate + phase);
  return m;
}

double rms(const Eigen::MatrixXd& m, Eigen::Index from, Eigen::Index to) {
  return std::sqrt(m.col(0).segment(from, to - from).squaredNorm() / static_cast<double>(to - from));
}

TEST(Resample, A40HzSineDoesNotAliasInto25Fps) {
  const Eigen::MatrixXd in = sine(40, 100, 1000);  // 10 s
  const Eigen::MatrixXd out = resample(in, 100, 25);
  ASSERT_EQ(out.rows(), 250);
  const double db = 20 * std::log10(rms(out, 0, out.rows()) / rms(in, 0, in.rows()));
  EXPECT_LE(db, -20.0) << "attenuation " << db << " dB";
  // What the test guards against: taking every 4th frame turns it into a full-size 10 Hz wave.
  Eigen::MatrixXd naive(250, 1);
  for (int j = 0; j < 250; ++j) naive(j, 0) = in(4 * j, 0);
  EXPECT_GT(20 * std::log10(rms(naive, 0, 250) / rms(in, 0, in.rows())), -3.0);
}

TEST(Resample, KeepsASlowSine) {
  const Eigen::MatrixXd in = sine(2, 100, 400);
  const Eigen::MatrixXd out = resample(in, 100, 25);
  const Eigen::MatrixXd expected = sine(2, 25, static_cast<int>(out.rows()));
  // Away from the ends (where the kernel is cut) the wave is unchanged to 1 %.
  EXPECT_LT((out - expected).middleRows(5, out.rows() - 10).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 0.02);  // ends too: the reflection keeps the slope
}

TEST(Resample, ConstantStaysConstantAndLengthsFollowTheDuration) {
  const Eigen::MatrixXd in = Eigen::MatrixXd::Constant(101, 3, 4.25);
  const Eigen::MatrixXd out = resample(in, 100, 25);
  EXPECT_EQ(out.rows(), 26);  // 0 .. 1 s inclusive
  EXPECT_LT((out.array() - 4.25).abs().maxCoeff(), 1e-12);
  EXPECT_EQ(resample(in, 100, 30).rows(), 31);
  EXPECT_EQ(resample(in, 100, 100), in);
  EXPECT_EQ(resample(Eigen::MatrixXd(0, 3), 100, 25).rows(), 0);
  EXPECT_THROW(resample(in, 0, 25), Error);
}

TEST(Resample, OutputGridCanBeShiftedAndSized) {
  // Markers at 100 Hz from t = 0 onto feature frames centred 16 ms later (half a 32 ms window).
  Eigen::MatrixXd ramp(200, 1);
  for (int i = 0; i < 200; ++i) ramp(i, 0) = 0.01 * i;  // value = time in seconds
  ResampleOptions o;
  o.output_start_s = 0.016;
  o.output_frames = 198;
  const Eigen::MatrixXd out = resample(ramp, 100, 100, o);
  ASSERT_EQ(out.rows(), 198);
  for (int j = 0; j < 198; ++j) EXPECT_NEAR(out(j, 0), 0.016 + 0.01 * j, 1e-3) << j;
  o.output_frames = 205;  // past the end: the last value is held
  const Eigen::MatrixXd longer = resample(ramp, 100, 100, o);
  ASSERT_EQ(longer.rows(), 205);
  EXPECT_NEAR(longer(204, 0), 1.99, 1e-9);
  o = ResampleOptions{};
  o.output_frames = 200;
  EXPECT_EQ(resample(ramp, 100, 100, o), ramp);
}

TEST(Resample, UpsamplesMarkerRatesToo) {
  const Eigen::MatrixXd in = sine(1, 30, 90);  // a 30 Hz capture (like Optotrak.c3d) -> 100 Hz
  const Eigen::MatrixXd out = resample(in, 30, 100);
  EXPECT_EQ(out.rows(), 297);
  const Eigen::MatrixXd expected = sine(1, 100, 297);
  EXPECT_LT((out - expected).middleRows(20, 257).cwiseAbs().maxCoeff(), 0.01);
}

}  // namespace
}  // namespace speechface::face

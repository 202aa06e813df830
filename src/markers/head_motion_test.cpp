#include "markers/head_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"

namespace speechface::markers {
namespace {

// A face: 4 rigid head markers and 14 face markers of which the lips and jaw move,
// in mm, at 100 Hz. This is the motion the speaker makes in the head's frame.
MarkerData speaking_face(int frames) {
  MarkerData data;
  data.labels = {"head_1", "head_2", "head_3", "head_4"};
  for (int i = 1; i <= 14; ++i) data.labels.push_back("face_" + std::to_string(i));
  data.rate = 100;
  data.resize(frames);
  const Eigen::Vector3d head[4] = {{-70, 60, 40}, {70, 60, 40}, {0, 110, 60}, {0, 20, 110}};
  for (int f = 0; f < frames; ++f) {
    const double t = f / data.rate;
    for (int i = 0; i < 4; ++i) data.at(f, i) = head[i];
    for (int i = 0; i < 14; ++i) {
      const double opening = 6 * std::sin(2 * std::numbers::pi * (2.0 + 0.3 * i) * t);
      data.at(f, 4 + i) = {-40 + 6.0 * i, -30 + opening * (i % 3), 80 + 0.5 * opening};
    }
  }
  return data;
}

Eigen::Isometry3d random_rigid_motion(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-0.25, 0.25);  // up to ~14 degrees per axis
  std::uniform_real_distribution<double> shift(-30, 30);      // mm
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  const double ax = angle(rng), ay = angle(rng), az = angle(rng);
  motion.linear() = (Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
  const double x = shift(rng), y = shift(rng), z = shift(rng);  // in this order, for the seed
  motion.translation() = Eigen::Vector3d(x, y, z);
  return motion;
}

TEST(Kabsch, RecoversAKnownTransform) {
  std::mt19937 rng(11);
  const Eigen::Isometry3d motion = random_rigid_motion(rng);
  const std::vector<Eigen::Vector3d> from = {{0, 0, 0}, {100, 0, 0}, {0, 50, 0}, {10, 20, 30}};
  std::vector<Eigen::Vector3d> to;
  for (const auto& p : from) to.push_back(motion * p);
  const Eigen::Isometry3d found = kabsch(from, to);
  EXPECT_LT((found.matrix() - motion.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(HeadMotion, RemovesAKnownRigidMotionToWithinAHundredthOfAMillimetre) {
  const MarkerData truth = speaking_face(300);
  MarkerData recorded = truth;
  std::mt19937 rng(5);
  for (int f = 0; f < recorded.frames; ++f) {
    const Eigen::Isometry3d motion = random_rigid_motion(rng);
    for (int m = 0; m < recorded.marker_count(); ++m) recorded.at(f, m) = motion * truth.at(f, m);
  }
  recorded.at(40, 1) = gap_position();  // 3 of 4 head markers still align the frame
  recorded.at(41, 0) = recorded.at(41, 2) = gap_position();  // 2 left: not stabilisable

  MarkerData stabilised = recorded;
  remove_head_motion(stabilised, {"head_1", "head_2", "head_3", "head_4"});

  // Stabilised frames equal the speaker's own motion up to one fixed placement (the
  // mean head pose), found from frame 0's head markers.
  std::vector<Eigen::Vector3d> placed, original;
  for (int i = 0; i < 4; ++i) {
    placed.push_back(stabilised.at(0, i));
    original.push_back(truth.at(0, i));
  }
  const Eigen::Isometry3d placement = kabsch(placed, original);
  double worst = 0;
  for (int f = 0; f < truth.frames; ++f) {
    if (f == 41) continue;
    for (int m = 0; m < truth.marker_count(); ++m) {
      if (f == 40 && m == 1) continue;
      worst = std::max(worst, (placement * stabilised.at(f, m) - truth.at(f, m)).norm());
    }
  }
  EXPECT_LT(worst, 0.01);  // mm
  for (int m = 0; m < stabilised.marker_count(); ++m) EXPECT_FALSE(stabilised.valid(41, m)) << m;

  // And the motion really was there before: the recorded lip moved by centimetres.
  EXPECT_GT((recorded.at(10, 5) - truth.at(10, 5)).norm(), 5.0);
}

TEST(HeadMotion, RefusesMissingOrTooFewHeadMarkers) {
  MarkerData data = speaking_face(5);
  EXPECT_THROW(remove_head_motion(data, {"head_1", "head_2"}), Error);
  try {
    remove_head_motion(data, {"head_1", "head_2", "nose"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("head marker 'nose'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace speechface::markers

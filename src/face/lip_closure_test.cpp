#include "face/lip_closure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"

namespace speechface::face {
namespace {

// Three markers, the lips' two among them; component 0 opens the lips (the lower lip goes
// down 1 mm per unit), component 1 moves the third marker only, component 2 the lips forward.
PcaFaceBasis lips_basis() {
  PcaFaceBasis pca;
  pca.marker_names = {"chin", "lip_upper", "lip_lower"};
  pca.base = Eigen::VectorXd::Zero(9);
  pca.base(4) = 0.3;  // lip_upper.y: the lips 0.3 mm apart at rest
  pca.components = Eigen::MatrixXd::Zero(9, 3);
  pca.components(7, 0) = -1.0;                          // lip_lower.y
  pca.components(0, 1) = 1.0;                           // chin.x
  pca.components(5, 2) = pca.components(8, 2) = 0.7071;  // both lips' z
  return pca;
}

Eigen::VectorXd face_with(const PcaFaceBasis& pca, double open, double chin) {
  Eigen::VectorXd w(3);
  w << open, chin, 0.0;
  return pca.reconstruct(w);
}

// Utterances "sil H A M A F A sil", 30 of them: M's lips are pressed (-0.5 mm) at its middle,
// F's shut on only every other one, A open 6 mm, H still at rest after the pause. `smoothing`: the mouth moves smoothly from
// target to target (a Gaussian of that many frames), as articulators do, and M's target is
// pressed harder, so only its middle is shut.
void make_corpus(const PcaFaceBasis& pca, std::vector<AlignedUtterance>& aligned, std::vector<Eigen::MatrixXd>& markers,
                 double smoothing = 0.0) {
  const std::vector<std::pair<std::string, int>> runs = {{"sil", 10}, {"H", 5}, {"A", 9}, {"M", 7}, {"A", 9}, {"F", 6}, {"A", 9}, {"sil", 10}};
  std::mt19937 rng(7);
  std::normal_distribution<double> speaker(0.0, 0.7);
  for (int u = 0; u < 30; ++u) {
    AlignedUtterance a;
    std::vector<double> open;
    const double vowel = 6.0 + (smoothing > 0 ? speaker(rng) : 0.0);
    for (const auto& [phone, length] : runs)
      for (int i = 0; i < length; ++i) {
        a.phone.push_back(phone);
        a.state.push_back(3 * i / length);
        open.push_back(phone == "sil" || phone == "H" ? 0.0 : phone == "A" ? vowel : phone == "M" ? (smoothing > 0 ? -3.0 : -0.8) : (u % 2 ? 0.2 : 4.0));
      }
    std::vector<double> moved = open;
    if (smoothing > 0)
      for (std::size_t t = 0; t < open.size(); ++t) {
        double sum = 0, weight = 0;
        for (std::size_t j = 0; j < open.size(); ++j) {
          const double d = (static_cast<double>(j) - static_cast<double>(t)) / smoothing, g = std::exp(-0.5 * d * d);
          sum += g * open[j], weight += g;
        }
        moved[t] = sum / weight;
      }
    Eigen::MatrixXd m(static_cast<Eigen::Index>(moved.size()), 9);
    for (std::size_t t = 0; t < moved.size(); ++t) m.row(static_cast<Eigen::Index>(t)) = face_with(pca, moved[t], 0.1 * u).transpose();
    a.weights = pca.project_frames(m);
    aligned.push_back(std::move(a));
    markers.push_back(std::move(m));
  }
}

TEST(LipClosure, LearnsThePhonesWhoseLipsAreShutAndTheirOpening) {
  const PcaFaceBasis pca = lips_basis();
  std::vector<AlignedUtterance> aligned;
  std::vector<Eigen::MatrixXd> markers;
  make_corpus(pca, aligned, markers);
  const LipClosure c = learn_lip_closure(pca, aligned, markers, {"sil"});
  // M always shut; F only half the time; silence never counts, nor H, shut only by the pause.
  EXPECT_EQ(c.phones, std::vector<std::string>{"M"});
  EXPECT_NEAR(c.opening_mm, 0.3 - 0.8, 1e-9);
  const LipGap gap(pca);
  ASSERT_TRUE(gap.known());
  EXPECT_NEAR(std::abs(gap.axis.y()), 1.0, 1e-9);  // the lips open vertically here
  EXPECT_NEAR(gap.opening(Eigen::Vector3d(2.0, 5.0, 3.0)), 2.3, 1e-9);  // nor the chin nor the lips' z open them
}

TEST(LipClosure, ClosesEachRunToItsOpeningAndFadesOverTheTaper) {
  const PcaFaceBasis pca = lips_basis();
  const LipGap gap(pca);
  LipClosure c;
  c.phones = {"M"};
  c.opening_mm = -0.5;
  c.taper_frames = 3;
  // 40 frames: A (open 4) until 15, M 15..23 open 1.5 (too open), A until 30, M 30..34 already
  // pressed (-1.0), then A.
  std::vector<std::string> phone;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(40, 3);
  for (int t = 0; t < 40; ++t) {
    const bool m = (t >= 15 && t < 23) || (t >= 30 && t < 34);
    phone.push_back(m ? "M" : "A");
    w(t, 0) = !m ? 4.0 : t < 23 ? 1.5 + 0.1 * std::abs(t - 19) : -1.3;
    w(t, 1) = 0.25 * t;
  }
  const Eigen::MatrixXd before = w;
  close_lips(c, gap, phone, w);
  // The narrowest frame (19) reaches the opening exactly, and so does the run's middle half.
  EXPECT_NEAR(gap.opening(w.row(19).transpose()), -0.5, 1e-9);
  for (int t = 17; t <= 20; ++t) EXPECT_NEAR((w.row(t) - before.row(t)).norm(), (w.row(19) - before.row(19)).norm(), 1e-12) << t;
  // Faded: less and less over the 3 frames around the hold, nothing further out.
  const double full = (w.row(19) - before.row(19)).norm();
  double last = full;
  for (int t = 16; t >= 14; --t) {
    const double moved = (w.row(t) - before.row(t)).norm();
    EXPECT_LT(moved, last) << t;
    EXPECT_GT(moved, 0.0) << t;
    last = moved;
  }
  EXPECT_EQ(w.row(13), before.row(13));
  EXPECT_EQ(w.row(25), before.row(25));
  // Only the opening moved: the chin's component is untouched everywhere.
  EXPECT_EQ(w.col(1), before.col(1));
  // A run already pressed beyond the opening is left as it is.
  EXPECT_EQ(w.middleRows(27, 13), before.middleRows(27, 13));
}

TEST(LipClosure, NothingClosesWithoutLipMarkersOrClosingPhones) {
  PcaFaceBasis pca = lips_basis();
  std::vector<AlignedUtterance> aligned;
  std::vector<Eigen::MatrixXd> markers;
  make_corpus(pca, aligned, markers);
  PcaFaceBasis unnamed = pca;
  unnamed.marker_names = {"a", "b", "c"};
  EXPECT_FALSE(LipGap(unnamed).known());
  EXPECT_TRUE(learn_lip_closure(unnamed, aligned, markers, {"sil"}).phones.empty());
  LipClosure c;
  c.phones = {"M"};
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(5, 3, 2.0);
  const Eigen::MatrixXd before = w;
  close_lips(c, LipGap(unnamed), std::vector<std::string>(5, "M"), w);
  EXPECT_EQ(w, before);
  EXPECT_THROW(close_lips(c, LipGap(pca), std::vector<std::string>(4, "M"), w), Error);  // a frame short
}

// Cross-validation on the corpus above: MLPG rounds M's short shut stretch off, so closing
// it brings the held-out faces nearer the recording and a closure is kept; the table lists
// "off" and every taper.
TEST(LipClosure, CrossValidationKeepsAClosureThatBringsHeldOutFacesCloser) {
  const PcaFaceBasis pca = lips_basis();
  std::vector<AlignedUtterance> aligned;
  std::vector<Eigen::MatrixXd> markers;
  make_corpus(pca, aligned, markers, 2.0);
  MappingOptions mapping;
  mapping.silence_phones = {"sil"};
  const LipClosure c = choose_lip_closure(pca, aligned, markers, mapping, Method::v_mlpg, {}, ClosureSelection{});
  ASSERT_EQ(c.candidates.size(), 1 + ClosureSelection{}.tapers.size());
  EXPECT_EQ(c.candidates.front().taper_frames, -1);
  EXPECT_EQ(c.folds, 5);
  ASSERT_EQ(c.phones, std::vector<std::string>{"M"});
  const ClosureCandidate* chosen = nullptr;
  for (const ClosureCandidate& k : c.candidates)
    if (k.taper_frames == c.taper_frames) chosen = &k;
  ASSERT_NE(chosen, nullptr);
  EXPECT_LT(chosen->error_mm, c.candidates.front().error_mm);
  EXPECT_LT(chosen->closure_mm, c.candidates.front().closure_mm);
}

}  // namespace
}  // namespace speechface::face

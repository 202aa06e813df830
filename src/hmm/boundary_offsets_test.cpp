#include "hmm/boundary_offsets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>

#include "core/error.h"
#include "hmm/phone_model.h"
#include "hmm/synthetic_test_data.h"
#include "testing.h"

namespace speechface::hmm {
namespace {

constexpr double kUnitsPerMs = 1e4;

// The Error `f` throws says `text`.
void expect_error_with(const std::function<void()>& f, const std::string& text) {
  const std::string message = testing::error_message(f);
  EXPECT_NE(message.find(text), std::string::npos) << message;
}

TEST(BoundaryOffsets, EachLevelShrinksTowardTheOneAboveAndPhonesTowardZero) {
  BoundaryOffsets o;
  o.shrinkage = 2.0;
  o.phones["T"].all = {-20.0, 8};
  o.phones["T"].after_silence = {-10.0, 3};
  o.phones["T"].after["AH"] = {-30.0, 2};
  const double phone = -20.0 * 8 / 10.0;  // -16
  const double after_silence = (-10.0 * 3 + 2.0 * phone) / 5.0;
  EXPECT_DOUBLE_EQ(o.offset_ms("sil", "T", true), after_silence);
  // No start after speech was seen: that side is the phone's mean, and the pair shrinks to it.
  EXPECT_DOUBLE_EQ(o.offset_ms("AH", "T", false), (-30.0 * 2 + 2.0 * phone) / 4.0);
  EXPECT_DOUBLE_EQ(o.offset_ms("IY", "T", false), phone);
  EXPECT_DOUBLE_EQ(o.offset_ms("AH", "K", false), 0.0);  // never seen: no offset
}

std::vector<BoundaryError> errors_with(double mean, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(mean, noise);
  std::vector<BoundaryError> out;
  for (int u = 0; u < 60; ++u)
    for (const char* phone : {"T", "K", "AA"}) out.push_back({u, "sil", phone, n(rng), true});
  return out;
}

TEST(BoundaryOffsets, CrossValidationShrinksNoiseAwayAndKeepsARealOffset) {
  // A real offset, well measured: the least shrinkage predicts held-out starts best.
  const BoundaryOffsets real = fit_boundary_offsets(errors_with(-15.0, 3.0, 1));
  EXPECT_DOUBLE_EQ(real.shrinkage, 1.0);
  EXPECT_NEAR(real.offset_ms("sil", "T", true), -15.0, 1.5);
  // Zero-mean noise: the most shrinkage, toward no offset.
  const BoundaryOffsets noise = fit_boundary_offsets(errors_with(0.0, 30.0, 2));
  EXPECT_DOUBLE_EQ(noise.shrinkage, 20.0);
  EXPECT_TRUE(fit_boundary_offsets({}).empty());
}

TEST(BoundaryOffsets, FailedAlignmentsAreLeftOutOfTheMeans) {
  // A word pulled 300 ms into its silence in every tenth utterance: with it in the mean, T's
  // offset would be -45 ms. Cross-validation leaves such starts out and keeps T's -15 ms.
  std::vector<BoundaryError> errors = errors_with(-15.0, 3.0, 3);
  for (BoundaryError& e : errors)
    if (e.phone == "T" && e.utterance % 10 == 0) e.error_ms = -315.0;
  const BoundaryOffsets fitted = fit_boundary_offsets(errors);
  EXPECT_GT(fitted.outlier_ms, 0.0);
  EXPECT_NEAR(fitted.offset_ms("sil", "T", true), -15.0, 1.5);
  const BoundaryOffsets kept_all = fit_boundary_offsets(errors, {1.0}, {0.0});
  EXPECT_NEAR(kept_all.offset_ms("sil", "T", true), -45.0, 2.0);
}

TEST(BoundaryOffsets, StartsAfterSilenceAndAfterSpeechAreTheirOwnMeans) {
  // T starts 10 ms late after silence and 20 ms early after speech, whatever the neighbour.
  std::vector<BoundaryError> errors;
  for (int u = 0; u < 60; ++u) {
    errors.push_back({u, "sil", "T", 10.0 + (u % 3 - 1), true});
    errors.push_back({u, u % 2 ? "AH" : "IY", "T", -20.0 + (u % 3 - 1), false});
  }
  const BoundaryOffsets fitted = fit_boundary_offsets(errors);
  EXPECT_NEAR(fitted.offset_ms("sp", "T", true), 10.0, 1.0);
  // A neighbour never seen before T takes the after-speech mean, not the phone's -5.
  EXPECT_NEAR(fitted.offset_ms("UW", "T", false), -20.0, 1.0);
}

TEST(BoundaryOffsets, JsonRoundTripsAndBadEntriesAreNamed) {
  BoundaryOffsets o;
  o.shrinkage = 5.0;
  o.outlier_ms = 60.0;
  o.phones["P"].all = {-12.5, 3};
  o.phones["P"].after_speech = {-14.0, 2};
  o.phones["P"].after["IY"] = {-7.25, 1};
  const BoundaryOffsets back = BoundaryOffsets::from_json(o.to_json(), "b.json");
  EXPECT_EQ(back.shrinkage, 5.0);
  EXPECT_EQ(back.outlier_ms, 60.0);
  EXPECT_EQ(back.offset_ms("IY", "P", false), o.offset_ms("IY", "P", false));
  EXPECT_EQ(back.offset_ms("AH", "P", false), o.offset_ms("AH", "P", false));
  EXPECT_EQ(back.offset_ms("sil", "P", true), o.offset_ms("sil", "P", true));
  nlohmann::json bad = o.to_json();
  bad["phones"]["P"]["after"]["IY"]["count"] = 0;
  expect_error_with([&] { BoundaryOffsets::from_json(bad, "b.json"); }, "b.json: phones.P.after.IY: expected");
  bad = o.to_json();
  bad["phones"]["P"]["after_speech"] = "late";
  expect_error_with([&] { BoundaryOffsets::from_json(bad, "b.json"); }, "b.json: phones.P.after_speech: expected");
  bad = o.to_json();
  bad["outlier_ms"] = -1;
  expect_error_with([&] { BoundaryOffsets::from_json(bad, "b.json"); }, "b.json: expected \"outlier_ms\"");
  expect_error_with([&] { BoundaryOffsets::from_json(nlohmann::json::object(), "b.json"); }, "b.json: expected \"format\"");
}

// sil a b sil over 40 frames, states 0 1 2 in runs.
DecodedPath four_phone_path(const HmmSet& set) {
  DecodedPath path;
  const std::vector<std::pair<std::string, int>> phones{{"sil", 10}, {"a", 9}, {"b", 12}, {"sil", 9}};
  int t = 0;
  for (const auto& [name, frames] : phones) {
    const int model = set.find(name);
    path.phones.push_back({model, t, t + frames});
    for (int f = 0; f < frames; ++f) path.frames.push_back({model, f * 3 / frames});
    t += frames;
  }
  return path;
}

TEST(BoundaryOffsets, PathLabelsMoveOnlyPhoneStartsAndKeepEveryLabelOpen) {
  const HmmSet set = testdata::true_models();
  const DecodedPath path = four_phone_path(set);
  const std::vector<Label> plain = path_labels(set, path, false);
  ASSERT_EQ(plain.size(), 4u);
  EXPECT_EQ(plain[1].start, label_time_at_frame(10, 40));
  BoundaryOffsets o;
  o.shrinkage = 0.0;
  o.phones["a"].all = {15.0, 10};      // aligned 15 ms late: written 15 ms earlier
  o.phones["b"].all = {-1000.0, 10};   // absurd: held at 40 % into a's label
  const std::vector<Label> moved = path_labels(set, path, false, o);
  EXPECT_EQ(moved[1].start, plain[1].start - 15 * static_cast<int64_t>(kUnitsPerMs));
  EXPECT_EQ(moved[0].end, moved[1].start);
  EXPECT_EQ(moved[2].start, plain[2].start + std::llround(0.4 * static_cast<double>(plain[2].end - plain[2].start)));
  EXPECT_EQ(moved[1].end, moved[2].start);
  EXPECT_EQ(moved[3].start, plain[3].start);
  // State level: the same phone starts; the states inside a phone stretch with it.
  const std::vector<Label> states = path_labels(set, path, true, o);
  const std::vector<Label> plain_states = path_labels(set, path, true);
  ASSERT_EQ(states.size(), 12u);
  EXPECT_EQ(states[3].start, moved[1].start);
  EXPECT_EQ(states[3].state, 0);
  EXPECT_EQ(states[6].start, moved[2].start);
  EXPECT_GT(states[4].start, plain_states[4].start);  // a's inner states follow its later end
  EXPECT_EQ(states[0].start, 0);  // the utterance start is fixed
  EXPECT_LT(states[1].start, plain_states[1].start);  // and sil's states shrink toward it
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_LT(states[i].start, states[i].end) << i;
    if (i > 0) {
      EXPECT_EQ(states[i].start, states[i - 1].end) << i;
    }
  }
}

// One Gaussian per state, one decoder setting: seconds for the synthetic phones.
RecipeOptions quick_recipe(int iterations) {
  RecipeOptions opt;
  opt.training.mixtures = 1;
  opt.training.iterations = iterations;
  opt.lm_scales = {3.0};
  opt.insertion_penalties = {0.0};
  return opt;
}

// Labels that put every phone start `late_ms` after where the acoustics change (a
// labelling convention the HMMs cannot see).
std::vector<TrainingUtterance> late_labelled(const HmmSet& truth, int count, unsigned seed, double late_ms) {
  std::vector<TrainingUtterance> data = testdata::corpus(truth, count, seed);
  for (TrainingUtterance& u : data) {
    const int frames = static_cast<int>(u.features.rows());
    for (const auto& [begin, end] : u.segments)
      u.label_starts.push_back(begin == 0 ? 0 : label_time_at_frame(begin, frames) + std::llround(late_ms * kUnitsPerMs));
  }
  return data;
}

TEST(BoundaryOffsets, TrainedModelLearnsTheLabelsConventionAndWritesIt) {
  const HmmSet truth = testdata::true_models();
  RecipeOptions opt = quick_recipe(2);
  opt.training.segment_tolerance = -1;  // free: the states follow the acoustics
  const PhoneModel model = train_phone_model(late_labelled(truth, 30, 3, 25.0), opt);
  ASSERT_FALSE(model.boundaries.empty());
  EXPECT_NEAR(model.boundaries.offset_ms("sil", "a", true), -25.0, 6.0);
  // On utterances it never saw, the written starts follow the labels, not the acoustics.
  double with = 0.0, without = 0.0;
  int starts = 0;
  for (const TrainingUtterance& u : late_labelled(truth, 10, 77, 25.0)) {
    const DecodedPath path = force_align_path(model.hmms, u.features, u.phones);
    const std::vector<Label> corrected = path_labels(model.hmms, path, false, model.boundaries);
    const std::vector<Label> plain = path_labels(model.hmms, path, false);
    if (corrected.size() != u.phones.size()) continue;  // an optional silence was added
    for (std::size_t i = 1; i < u.phones.size(); ++i, ++starts) {
      with += std::abs(static_cast<double>(corrected[i].start - u.label_starts[i])) / kUnitsPerMs;
      without += std::abs(static_cast<double>(plain[i].start - u.label_starts[i])) / kUnitsPerMs;
    }
  }
  ASSERT_GT(starts, 30);
  EXPECT_GT(without / starts, 18.0);
  EXPECT_LT(with / starts, 8.0);
  // Kept in the model folder; a model trained without times takes a stale file away.
  testing::TempDir dir;
  save_phone_model(dir.path() / "m", model);
  EXPECT_EQ(load_phone_model(dir.path() / "m").boundaries.offset_ms("b", "a", false), model.boundaries.offset_ms("b", "a", false));
  auto untimed = testdata::corpus(truth, 12, 4);
  for (auto& u : untimed) u.segments.clear();
  const PhoneModel plain_model = train_phone_model(untimed, opt);
  EXPECT_TRUE(plain_model.boundaries.empty());
  save_phone_model(dir.path() / "m", plain_model);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "m" / kBoundaryOffsetsFile));
  EXPECT_TRUE(load_phone_model(dir.path() / "m").boundaries.empty());
}

TEST(BoundaryOffsets, ABrokenFileIsAnErrorNamingIt) {
  const HmmSet truth = testdata::true_models();
  auto data = testdata::corpus(truth, 12, 4);
  for (auto& u : data) u.segments.clear();
  const RecipeOptions opt = quick_recipe(1);
  testing::TempDir dir;
  save_phone_model(dir.path() / "m", train_phone_model(data, opt));
  std::ofstream(dir.path() / "m" / kBoundaryOffsetsFile) << "{\"format\": \"speechface-boundary-offsets 1\"}";
  expect_error_with([&] { load_phone_model(dir.path() / "m"); }, "boundaries.json: expected \"shrinkage\"");
}

}  // namespace
}  // namespace speechface::hmm

#include "hmm/train.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "hmm/mmf.h"
#include "hmm/synthetic_test_data.h"

namespace speechface::hmm {
namespace {

std::vector<TrainingUtterance> without_times(std::vector<TrainingUtterance> data) {
  for (auto& u : data) u.segments.clear();
  return data;
}

TEST(Train, BaumWelchIncreasesTheLikelihoodEveryIteration) {
  const HmmSet truth = testdata::true_models();
  const auto data = without_times(testdata::corpus(truth, 24, 3));
  TrainingOptions opt;
  HmmSet set = flat_start(data, opt);
  ASSERT_EQ(set.model_count(), truth.model_count());
  double previous = -1e300;
  for (int it = 0; it < 6; ++it) {
    const ReestimationResult r = baum_welch_iteration(set, data, 2);
    EXPECT_GT(r.log_likelihood, previous) << "iteration " << it;
    previous = r.log_likelihood;
  }
}

TEST(Train, ResultDoesNotDependOnTheThreadCount) {
  const HmmSet truth = testdata::true_models();
  const auto data = without_times(testdata::corpus(truth, 12, 5));
  HmmSet one = flat_start(data, {}), three = one;
  for (int it = 0; it < 2; ++it) {
    baum_welch_iteration(one, data, 1);
    baum_welch_iteration(three, data, 3);
  }
  EXPECT_EQ(format_mmf(one), format_mmf(three));
}

// Expected frames in the states of `phone`, of the model before the iteration.
double phone_occupancy(const HmmSet& set, const ReestimationResult& r, const std::string& phone) {
  double frames = 0.0;
  for (int s : set.model(set.find(phone)).states) frames += r.state_occupancy[static_cast<std::size_t>(s)];
  return frames;
}

TEST(Train, TimedLabelsConfineEachPhoneToItsSegment) {
  const HmmSet truth = testdata::true_models();
  auto data = testdata::corpus(truth, 16, 9);
  // Labels that give every "a" two frames of its right neighbour: the acoustics disagree.
  double labelled = 0.0;
  for (auto& u : data)
    for (std::size_t i = 0; i + 1 < u.phones.size(); ++i)
      if (u.phones[i] == "a" && u.segments[i + 1].second - u.segments[i + 1].first > 5) {
        u.segments[i].second += 2;
        u.segments[i + 1].first += 2;
      }
  for (const auto& u : data)
    for (std::size_t i = 0; i < u.phones.size(); ++i)
      if (u.phones[i] == "a") labelled += u.segments[i].second - u.segments[i].first;
  HmmSet set = flat_start(data, {});
  viterbi_initialise(set, data);
  HmmSet confined = set, free = set;
  const double in_segments = phone_occupancy(set, baum_welch_iteration(confined, data, 1, 0), "a");
  const double anywhere = phone_occupancy(set, baum_welch_iteration(free, data, 1, -1), "a");
  EXPECT_NEAR(in_segments, labelled, 0.01);
  EXPECT_LT(anywhere, labelled - 10.0);  // free, the states keep to where the spectrum is "a"
}

TEST(Train, ASegmentTooShortForItsModelLeavesItsUtteranceFree) {
  const HmmSet truth = testdata::true_models();
  auto data = testdata::corpus(truth, 4, 9);
  TrainingUtterance& u = data.front();
  u.segments[1].second = u.segments[1].first + 1;  // one frame for a three-state model
  u.segments[2].first = u.segments[1].second;
  HmmSet set = flat_start(data, {});
  const ReestimationResult r = baum_welch_iteration(set, data, 1, 0);
  EXPECT_EQ(r.utterances, 4);
  EXPECT_TRUE(std::isfinite(r.log_likelihood));
}

TEST(Train, MixtureSplittingFollowsEachStatesOccupancy) {
  const HmmSet truth = testdata::true_models();
  const auto data = testdata::corpus(truth, 24, 3);
  auto component_counts = [&](double min_frames) {
    TrainingOptions opt;
    opt.mixtures = 8;
    opt.iterations = 2;
    opt.min_frames_per_component = min_frames;
    HmmSet set = train_hmms(data, opt);
    std::vector<int> counts;
    for (const StateEntry& s : set.states()) counts.push_back(s.gmm.size());
    // The occupancy that the splitting saw (one more pass counts it; its update is dropped).
    return std::pair{counts, baum_welch_iteration(set, data, 2).state_occupancy};
  };
  for (int n : component_counts(0).first) EXPECT_EQ(n, 8);     // off: every state gets all
  for (int n : component_counts(1e9).first) EXPECT_EQ(n, 1);   // nothing has the frames to split
  // In between: a state has more than one component only with the frames for them (up to
  // the factor 2 of one split stage, and the drift of the occupancy between iterations),
  // and better-seen states get at least as many as the least-seen.
  constexpr double min_frames = 20;
  const auto [counts, occupancy] = component_counts(min_frames);
  ASSERT_EQ(counts.size(), occupancy.size());
  std::size_t most = 0, least = 0;
  for (std::size_t s = 0; s < counts.size(); ++s) {
    if (counts[s] > 1) {
      EXPECT_GE(occupancy[s], 0.4 * min_frames * counts[s]) << "state " << s;
    }
    if (occupancy[s] > occupancy[most]) most = s;
    if (occupancy[s] < occupancy[least]) least = s;
  }
  EXPECT_GT(counts[most], counts[least]);
}

TEST(Train, TimedLabelsRecoverTheTrueMeans) {
  const HmmSet truth = testdata::true_models();
  const auto data = testdata::corpus(truth, 30, 11);
  TrainingOptions opt;
  opt.mixtures = 2;
  opt.iterations = 2;
  int reports = 0;
  opt.progress = [&](const IterationReport& r) {
    ++reports;
    EXPECT_LT(r.log_likelihood_per_frame, 0.0);
    EXPECT_GT(r.frames, 0);
  };
  const HmmSet set = train_hmms(data, opt);
  EXPECT_EQ(reports, 4);
  for (int m = 0; m < truth.model_count(); ++m) {
    const int mine = set.find(truth.model_name(m));
    ASSERT_GE(mine, 0);
    for (int s = 0; s < 3; ++s) {
      const Gmm& g = set.states()[set.model(mine).states[s]].gmm;
      ASSERT_EQ(g.size(), 2);
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(truth.dimension());
      for (int c = 0; c < 2; ++c) mean += g.weights[c] * g.components[c].mean;
      const Eigen::VectorXd true_mean = truth.states()[truth.model(m).states[s]].gmm.components[0].mean;
      EXPECT_LT((mean - true_mean).norm(), 0.5) << truth.model_name(m) << " state " << s;
    }
  }
}

TEST(Train, BadLabelsGiveClearErrors) {
  const HmmSet truth = testdata::true_models();
  auto data = without_times(testdata::corpus(truth, 4, 1));
  HmmSet set = flat_start(data, {});
  auto empty = data;
  empty[1].phones.clear();
  try {
    flat_start(empty, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "utterance " + data[1].name + ": the phone sequence is empty");
  }
  auto too_long = data;
  too_long[2].features.conservativeResize(5, Eigen::NoChange);
  try {
    baum_welch_iteration(set, too_long, 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("utterance " + data[2].name + ": the phone sequence needs at least"),
              std::string::npos)
        << e.what();
  }
  auto unknown = data;
  unknown[0].phones[1] = "zz";
  EXPECT_THROW(baum_welch_iteration(set, unknown, 1), Error);
}

}  // namespace
}  // namespace speechface::hmm

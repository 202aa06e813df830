#include "hmm/decode.h"

#include <cmath>

#include "core/error.h"
#include "hmm/sequence_graph.h"

namespace speechface::hmm {
namespace {

struct Aligned {
  std::vector<PhoneSegment> segments;
  std::vector<int> states;  // per frame
  double log_likelihood = 0.0;
};

DecodedPath to_path(const Aligned& a) {
  DecodedPath out;
  out.frames.resize(a.states.size());
  for (const PhoneSegment& s : a.segments)
    for (int t = s.begin; t < s.end; ++t) out.frames[static_cast<std::size_t>(t)] = {s.model, a.states[static_cast<std::size_t>(t)]};
  out.phones = a.segments;
  out.log_likelihood = a.log_likelihood;
  return out;
}

Aligned align(const HmmSet& set, const Eigen::MatrixXf& features, const std::vector<std::string>& phones) {
  if (features.cols() != set.dimension())
    throw Error("forced alignment: features have " + std::to_string(features.cols()) +
                " dimensions but the HMM set expects " + std::to_string(set.dimension()));
  const SequenceGraph g = build_sequence_graph(set, sequence_elements(set, phones, "forced alignment"));
  require_frames(g, features.rows(), "forced alignment");
  const GmmScorer scorer(set.pool_gmms());
  Aligned out;
  const std::vector<int> path =
      viterbi_path(g, node_log_likelihoods(g, scorer, features), "forced alignment", &out.log_likelihood);
  for (std::size_t t = 0; t < path.size(); ++t) {
    const auto& node = g.nodes[static_cast<std::size_t>(path[t])];
    const int frame = static_cast<int>(t);
    if (out.segments.empty() || g.nodes[static_cast<std::size_t>(path[t - 1])].element != node.element)
      out.segments.push_back({node.model, frame, frame + 1});
    else
      out.segments.back().end = frame + 1;
    out.states.push_back(node.state);
  }
  return out;
}

// The phone loop, flattened: every emitting state of every model gets a global index.
struct PhoneLoop {
  std::vector<int> first;      // first global state of each model (size models + 1)
  std::vector<int> model_of, state_of, pdf;
  std::vector<Eigen::MatrixXd> log_a;  // per model: (n+2)x(n+2) log transitions
  explicit PhoneLoop(const HmmSet& set) {
    first.push_back(0);
    for (int m = 0; m < set.model_count(); ++m) {
      const HmmModel& model = set.model(m);
      for (int s = 0; s < model.emitting_count(); ++s) {
        model_of.push_back(m);
        state_of.push_back(s);
        pdf.push_back(model.states[s]);
      }
      first.push_back(first.back() + model.emitting_count());
      log_a.push_back(set.transitions()[model.transition].probs.array().log().matrix());
    }
  }
  int size() const { return first.back(); }
};

Aligned decode_loop(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                    const DecodeOptions& opt) {
  if (features.cols() != set.dimension())
    throw Error("recognition: features have " + std::to_string(features.cols()) +
                " dimensions but the HMM set expects " + std::to_string(set.dimension()));
  if (features.rows() == 0) throw Error("recognition: the audio has no frames");
  if (bigram.model_count() != set.model_count())
    throw Error("recognition: the phone bigram covers " + std::to_string(bigram.model_count()) +
                " phones but the HMM set has " + std::to_string(set.model_count()));
  const PhoneLoop loop(set);
  const GmmScorer scorer(set.pool_gmms());
  const int models = set.model_count();
  const int states = loop.size();
  const auto frames = static_cast<int>(features.rows());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = features;

  // Scaled bigram plus insertion penalty: the cost of entering `next` after `previous`.
  Eigen::MatrixXd enter(models + 1, models);  // row `models` = utterance start
  for (int p = 0; p <= models; ++p)
    for (int q = 0; q < models; ++q)
      enter(p, q) = opt.lm_scale * bigram.log_prob(p == models ? PhoneBigram::kBoundary : p, q) + opt.insertion_penalty;

  // back(s, t): >= 0 predecessor state inside the same phone; -1 utterance start;
  // <= -2 entered from the exit of state (-back - 2), i.e. a phone boundary.
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic> back(states, frames);
  std::vector<double> score(static_cast<std::size_t>(states), kLogZero), next(score);
  std::vector<double> exit_score(static_cast<std::size_t>(models));
  std::vector<int> exit_state(static_cast<std::size_t>(models));
  double best_prev = 0.0;
  for (int t = 0; t < frames; ++t) {
    const double threshold = best_prev - opt.beam;
    // Best way out of each model at the previous frame.
    for (int p = 0; p < models; ++p) {
      exit_score[p] = kLogZero;
      exit_state[p] = -1;
      if (t == 0) continue;
      const int n = loop.first[p + 1] - loop.first[p];
      for (int i = 0; i < n; ++i) {
        const double v = score[loop.first[p] + i] + loop.log_a[p](i + 1, n + 1);
        if (v > exit_score[p]) exit_score[p] = v, exit_state[p] = loop.first[p] + i;
      }
    }
    double best = kLogZero;
    for (int q = 0; q < models; ++q) {
      double entry = kLogZero;
      int entry_from = -1;
      if (t == 0) {
        entry = enter(models, q);
      } else {
        for (int p = 0; p < models; ++p) {
          if (exit_score[p] < threshold) continue;
          const double v = exit_score[p] + enter(p, q);
          if (v > entry) entry = v, entry_from = exit_state[p];
        }
      }
      if (entry < threshold) entry = kLogZero;
      const int base = loop.first[q];
      const int n = loop.first[q + 1] - base;
      for (int j = 0; j < n; ++j) {
        double v = entry == kLogZero ? kLogZero : entry + loop.log_a[q](0, j + 1);
        int from = t == 0 ? -1 : -entry_from - 2;
        if (t > 0)
          for (int i = 0; i < n; ++i) {
            const double s = score[base + i];
            if (s < threshold) continue;
            const double w = s + loop.log_a[q](i + 1, j + 1);
            if (w > v) v = w, from = base + i;
          }
        if (v == kLogZero || v < threshold) {
          next[base + j] = kLogZero;
          continue;
        }
        v += scorer.log_likelihood(loop.pdf[base + j], x.row(t).data());
        next[base + j] = v;
        back(base + j, t) = from;
        if (v > best) best = v;
      }
    }
    if (best == kLogZero) throw Error("recognition: every path was pruned at frame " + std::to_string(t));
    score.swap(next);
    best_prev = best;
  }
  // Best way out at the last frame, weighted by P(</s> | phone).
  double final_score = kLogZero;
  int s = -1;
  for (int p = 0; p < models; ++p) {
    const int n = loop.first[p + 1] - loop.first[p];
    for (int i = 0; i < n; ++i) {
      const double v = score[loop.first[p] + i] + loop.log_a[p](i + 1, n + 1) +
                       opt.lm_scale * bigram.log_prob(p, PhoneBigram::kBoundary);
      if (v > final_score) final_score = v, s = loop.first[p] + i;
    }
  }
  if (s < 0) throw Error("recognition: no path reaches the end of the audio");
  Aligned out;
  out.log_likelihood = final_score;
  out.states.resize(static_cast<std::size_t>(frames));
  std::vector<int> starts;
  for (int t = frames - 1; t >= 0; --t) {
    out.states[static_cast<std::size_t>(t)] = s;
    const int b = back(s, t);
    if (b >= 0) {
      s = b;
    } else {
      starts.push_back(t);
      if (b <= -2) s = -b - 2;
    }
  }
  for (auto it = starts.rbegin(); it != starts.rend(); ++it) {
    const int begin = *it;
    const int end = (it + 1 == starts.rend()) ? frames : *(it + 1);
    out.segments.push_back({loop.model_of[out.states[static_cast<std::size_t>(begin)]], begin, end});
  }
  for (int& st : out.states) st = loop.state_of[st];
  return out;
}

}  // namespace

std::vector<FrameState> force_align(const HmmSet& set, const Eigen::MatrixXf& features,
                                    const std::vector<std::string>& phones) {
  return to_path(align(set, features, phones)).frames;
}

DecodedPath force_align_path(const HmmSet& set, const Eigen::MatrixXf& features,
                             const std::vector<std::string>& phones) {
  return to_path(align(set, features, phones));
}

std::vector<FrameState> recognize(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                                  const DecodeOptions& options) {
  return to_path(decode_loop(set, bigram, features, options)).frames;
}

DecodedPath recognize_path(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                           const DecodeOptions& options) {
  return to_path(decode_loop(set, bigram, features, options));
}

}  // namespace speechface::hmm

#include "hmm/decode.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"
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

// The frame before `back` in a back pointer (see decode_loop); -1 at the utterance start.
int predecessor(int back) { return back >= 0 ? back : back <= -2 ? -back - 2 : -1; }

// Back-pointer columns of the frames [first_frame, first_frame + columns) whose states
// are not decided yet; decided frames are dropped from the front.
class UndecidedFrames {
 public:
  explicit UndecidedFrames(int states) : states_(states) {}
  int first_frame() const { return first_; }
  void add_frame() { back_.resize(back_.size() + static_cast<std::size_t>(states_), -1); }
  int& at(int state, int frame) {
    return back_[static_cast<std::size_t>(frame - first_) * static_cast<std::size_t>(states_) +
                 static_cast<std::size_t>(state)];
  }
  void drop_until(int frame) {
    const auto n = static_cast<std::ptrdiff_t>(frame - first_) * states_;
    back_.erase(back_.begin(), back_.begin() + n);
    first_ = frame;
  }
  // The state at `frame` on the path that ends in `state` at `last`.
  int ancestor(int state, int last, int frame) {
    for (int t = last; t > frame; --t) state = predecessor(at(state, t));
    return state;
  }
  // The latest frame where every live hypothesis at `last` (score above kLogZero) runs
  // through one state: {state, frame}, or {-1, -1} when they have not merged since
  // first_frame.
  std::pair<int, int> merge_point(const std::vector<double>& score, int last) {
    live_.clear();
    for (int s = 0; s < states_; ++s)
      if (score[static_cast<std::size_t>(s)] != kLogZero) live_.push_back(s);
    for (int t = last; t >= first_; --t) {
      if (live_.size() == 1) return {live_[0], t};
      if (t == first_) break;
      for (int& s : live_) s = predecessor(at(s, t));
      std::sort(live_.begin(), live_.end());
      live_.erase(std::unique(live_.begin(), live_.end()), live_.end());
    }
    return {-1, -1};
  }

 private:
  int states_;
  int first_ = 0;
  std::vector<int> back_;
  std::vector<int> live_;
};

// What both passes over the phone loop need of their inputs.
void require_loop_inputs(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features) {
  if (features.cols() != set.dimension())
    throw Error("recognition: features have " + std::to_string(features.cols()) +
                " dimensions but the HMM set expects " + std::to_string(set.dimension()));
  if (features.rows() == 0) throw Error("recognition: the audio has no frames");
  if (bigram.model_count() != set.model_count())
    throw Error("recognition: the phone bigram covers " + std::to_string(bigram.model_count()) +
                " phones but the HMM set has " + std::to_string(set.model_count()));
}

Aligned decode_loop(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                    const DecodeOptions& opt) {
  require_loop_inputs(set, bigram, features);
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
  // <= -2 entered from the exit of state (-back - 2), i.e. a phone boundary. Only the
  // columns of undecided frames are kept (UndecidedFrames); decided ones go to `out`.
  UndecidedFrames back(states);
  Aligned out;
  std::vector<char> starts_phone;  // per decided frame: the frame enters a new phone
  const auto decide = [&](int state, int last_frame) {
    const auto first = static_cast<int>(out.states.size());
    out.states.resize(static_cast<std::size_t>(last_frame) + 1);
    starts_phone.resize(out.states.size());
    for (int t = last_frame; t >= first; --t) {
      out.states[static_cast<std::size_t>(t)] = state;
      const int b = back.at(state, t);
      starts_phone[static_cast<std::size_t>(t)] = b < 0;
      state = predecessor(b);
    }
    back.drop_until(last_frame + 1);
  };
  std::vector<double> score(static_cast<std::size_t>(states), kLogZero), next(score);
  std::vector<double> exit_score(static_cast<std::size_t>(models));
  std::vector<int> exit_state(static_cast<std::size_t>(models));
  double best_prev = 0.0;
  for (int t = 0; t < frames; ++t) {
    back.add_frame();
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
    int best_state = -1;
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
        back.at(base + j, t) = from;
        if (v > best) best = v, best_state = base + j;
      }
    }
    if (best == kLogZero) throw Error("recognition: every path was pruned at frame " + std::to_string(t));
    score.swap(next);
    best_prev = best;

    if (t + 1 < frames && (t + 1) % std::max(opt.traceback_interval, 1) == 0) {
      if (const auto [state, frame] = back.merge_point(score, t); frame >= 0) decide(state, frame);
    }
    if (t + 1 - back.first_frame() > std::max(opt.max_undecided_frames, 2)) {
      // No merge for far too long: the best hypothesis decides the older half.
      const int frame = t - std::max(opt.max_undecided_frames, 2) / 2;
      const int state = back.ancestor(best_state, t, frame);
      for (int s = 0; s < states; ++s)
        if (score[s] != kLogZero && back.ancestor(s, t, frame) != state) score[s] = kLogZero;
      decide(state, frame);
    }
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
  out.log_likelihood = final_score;
  decide(s, frames - 1);
  for (int t = 0; t < frames; ++t) {
    if (!starts_phone[static_cast<std::size_t>(t)]) continue;
    if (!out.segments.empty()) out.segments.back().end = t;
    out.segments.push_back({loop.model_of[out.states[static_cast<std::size_t>(t)]], t, frames});
  }
  for (int& st : out.states) st = loop.state_of[st];
  return out;
}

}  // namespace

LoopPosteriors loop_posteriors(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                               const DecodeOptions& opt, double scale) {
  require_loop_inputs(set, bigram, features);
  if (!(scale > 0) || !std::isfinite(scale)) throw Error("recognition: the posterior scale must be positive");
  const PhoneLoop loop(set);
  const GmmScorer scorer(set.pool_gmms());
  const int models = set.model_count(), states = loop.size();
  const auto frames = static_cast<int>(features.rows());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = features;

  // Linear domain, every log score times `scale`: transitions a^scale, the bigram's entering
  // weights, and each frame's emissions relative to its best state (so nothing underflows
  // that matters; the per-frame factors cancel in the posteriors).
  std::vector<Eigen::MatrixXd> a;
  for (const Eigen::MatrixXd& la : loop.log_a) a.push_back((scale * la.array()).exp().matrix());
  Eigen::MatrixXd enter(models, models);  // previous x next
  Eigen::VectorXd start(models), finish(models);
  for (int q = 0; q < models; ++q) {
    start(q) = std::exp(scale * (opt.lm_scale * bigram.log_prob(PhoneBigram::kBoundary, q) + opt.insertion_penalty));
    finish(q) = std::exp(scale * opt.lm_scale * bigram.log_prob(q, PhoneBigram::kBoundary));
    for (int p = 0; p < models; ++p)
      enter(p, q) = std::exp(scale * (opt.lm_scale * bigram.log_prob(p, q) + opt.insertion_penalty));
  }
  // The emissions are most of the cost, and each frame's are independent: spread over the
  // cores in blocks of frames (each block writes only its own rows, so the result does not
  // depend on the thread count).
  Eigen::MatrixXd b(frames, states);
  constexpr int kBlock = 256;
  parallel_for(static_cast<std::size_t>((frames + kBlock - 1) / kBlock), 0, [&](std::size_t block) {
    const int end = std::min(frames, static_cast<int>(block + 1) * kBlock);
    for (int t = static_cast<int>(block) * kBlock; t < end; ++t) {
      for (int g = 0; g < states; ++g) b(t, g) = scale * scorer.log_likelihood(loop.pdf[g], x.row(t).data());
      b.row(t) = (b.row(t).array() - b.row(t).maxCoeff()).exp();
    }
  });
  auto width = [&](int m) { return loop.first[m + 1] - loop.first[m]; };

  // Forward, each frame normalised to sum 1.
  Eigen::MatrixXd alpha = Eigen::MatrixXd::Zero(frames, states);
  Eigen::VectorXd exits(models), entry(models);
  for (int t = 0; t < frames; ++t) {
    if (t == 0) {
      entry = start;
    } else {
      for (int p = 0; p < models; ++p) {
        const int n = width(p);
        double e = 0;
        for (int i = 0; i < n; ++i) e += alpha(t - 1, loop.first[p] + i) * a[p](i + 1, n + 1);
        exits(p) = e;
      }
      entry = enter.transpose() * exits;
    }
    for (int q = 0; q < models; ++q) {
      const int base = loop.first[q], n = width(q);
      for (int j = 0; j < n; ++j) {
        double v = entry(q) * a[q](0, j + 1);
        if (t > 0)
          for (int i = 0; i < n; ++i) v += alpha(t - 1, base + i) * a[q](i + 1, j + 1);
        alpha(t, base + j) = v * b(t, base + j);
      }
    }
    const double sum = alpha.row(t).sum();
    if (!(sum > 0) || !std::isfinite(sum))
      throw Error("recognition: no path of the phone loop reaches frame " + std::to_string(t));
    alpha.row(t) /= sum;
  }
  // Backward, each frame normalised likewise (a per-frame factor cancels in gamma).
  Eigen::MatrixXd beta(frames, states);
  for (int p = 0; p < models; ++p)
    for (int i = 0; i < width(p); ++i) beta(frames - 1, loop.first[p] + i) = a[p](i + 1, width(p) + 1) * finish(p);
  Eigen::VectorXd entries(models), onward(states);
  for (int t = frames - 1; t >= 0; --t) {
    if (t < frames - 1) {
      onward = b.row(t + 1).transpose().cwiseProduct(beta.row(t + 1).transpose());
      for (int q = 0; q < models; ++q) {
        double v = 0;
        for (int j = 0; j < width(q); ++j) v += a[q](0, j + 1) * onward(loop.first[q] + j);
        entries(q) = v;
      }
      const Eigen::VectorXd out = enter * entries;
      for (int p = 0; p < models; ++p) {
        const int base = loop.first[p], n = width(p);
        for (int i = 0; i < n; ++i) {
          double v = a[p](i + 1, n + 1) * out(p);
          for (int j = 0; j < n; ++j) v += a[p](i + 1, j + 1) * onward(base + j);
          beta(t, base + i) = v;
        }
      }
    }
    const double m = beta.row(t).maxCoeff();
    if (m > 0) beta.row(t) /= m;
  }
  LoopPosteriors out;
  out.gamma = alpha.cwiseProduct(beta);
  for (int t = 0; t < frames; ++t) {
    const double sum = out.gamma.row(t).sum();
    if (!(sum > 0) || !std::isfinite(sum))
      throw Error("recognition: no path of the phone loop runs through frame " + std::to_string(t));
    out.gamma.row(t) /= sum;
  }
  for (int g = 0; g < states; ++g) out.state.push_back({loop.model_of[g], loop.state_of[g]});
  return out;
}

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

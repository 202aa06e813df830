#include "hmm/train.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <set>
#include <thread>

#include "core/error.h"
#include "hmm/decode.h"
#include "hmm/sequence_graph.h"

namespace speechface::hmm {

std::string IterationReport::summary() const {
  char text[160];
  std::snprintf(text, sizeof text, "%s, %d mix, iteration %d/%d: log-likelihood/frame %.3f (%.1f s)", stage.c_str(),
                mixtures, iteration, iterations, log_likelihood_per_frame, seconds);
  return text;
}
namespace {

// Sufficient statistics of one re-estimation, for every pool state and matrix.
struct Accumulators {
  std::vector<Eigen::VectorXd> occupancy;     // [state](component)
  std::vector<Eigen::MatrixXd> sum, sum_sq;   // [state] dimension x components
  std::vector<Eigen::MatrixXd> transitions;   // [matrix] expected transition counts
  double log_likelihood = 0.0;
  long frames = 0;
  int utterances = 0;

  explicit Accumulators(const HmmSet& set) {
    for (const StateEntry& s : set.states()) {
      occupancy.push_back(Eigen::VectorXd::Zero(s.gmm.size()));
      sum.push_back(Eigen::MatrixXd::Zero(set.dimension(), s.gmm.size()));
      sum_sq.push_back(Eigen::MatrixXd::Zero(set.dimension(), s.gmm.size()));
    }
    for (const TransitionEntry& t : set.transitions())
      transitions.push_back(Eigen::MatrixXd::Zero(t.probs.rows(), t.probs.cols()));
  }
  void add(const Accumulators& o) {
    for (std::size_t s = 0; s < occupancy.size(); ++s) {
      occupancy[s] += o.occupancy[s];
      sum[s] += o.sum[s];
      sum_sq[s] += o.sum_sq[s];
    }
    for (std::size_t t = 0; t < transitions.size(); ++t) transitions[t] += o.transitions[t];
    log_likelihood += o.log_likelihood;
    frames += o.frames;
    utterances += o.utterances;
  }
};

// Posteriors below this are left out of the statistics (HTK prunes the same way).
constexpr double kMinLogPosterior = -14.0;

// Keeps the states of every labelled phone within its segment widened by `tolerance` frames:
// outside it their log-likelihoods become log 0. Elements the labels do not name (an optional
// silence added at an end) stay free.
void confine_to_segments(const SequenceGraph& g, const std::vector<SequenceElement>& sequence,
                         const TrainingUtterance& u, int tolerance, Eigen::MatrixXd& ll) {
  const int lead = sequence.front().optional ? 1 : 0;  // an added leading silence has no segment
  for (std::size_t j = 0; j < g.nodes.size(); ++j) {
    const int phone = g.nodes[j].element - lead;
    if (phone < 0 || phone >= static_cast<int>(u.segments.size())) continue;
    const auto [begin, end] = u.segments[static_cast<std::size_t>(phone)];
    for (Eigen::Index t = 0; t < ll.rows(); ++t)
      if (t < begin - tolerance || t >= end + tolerance) ll(t, static_cast<Eigen::Index>(j)) = kLogZero;
  }
}

// Forward-backward over one utterance's composite HMM, adding its statistics to `acc`.
// segment_tolerance >= 0 and labelled times: confined to them (confine_to_segments); when
// no path fits the confined graph (a segment shorter than its model), the whole utterance
// is free as HERest's.
void accumulate_utterance(const HmmSet& set, const GmmScorer& scorer, const TrainingUtterance& u,
                          int segment_tolerance, Accumulators& acc) {
  const std::vector<SequenceElement> sequence = sequence_elements(set, u.phones, "utterance " + u.name);
  const SequenceGraph g = build_sequence_graph(set, sequence);
  const Eigen::Index frames = u.features.rows();
  require_frames(g, frames, "utterance " + u.name);
  Eigen::MatrixXd ll = node_log_likelihoods(g, scorer, u.features);
  const bool confined = segment_tolerance >= 0 && !u.segments.empty();
  if (confined) confine_to_segments(g, sequence, u, segment_tolerance, ll);
  const auto n = static_cast<Eigen::Index>(g.nodes.size());
  // Node-major (n x frames) so one frame's column is contiguous.
  Eigen::MatrixXd alpha = Eigen::MatrixXd::Constant(n, frames, kLogZero);
  Eigen::MatrixXd beta = Eigen::MatrixXd::Constant(n, frames, kLogZero);
  for (const auto& arc : g.arcs)
    if (arc.from < 0 && arc.to >= 0) alpha(arc.to, 0) = log_add(alpha(arc.to, 0), arc.log_prob + ll(0, arc.to));
  for (Eigen::Index t = 1; t < frames; ++t) {
    for (const auto& arc : g.arcs) {
      if (arc.from < 0 || arc.to < 0) continue;
      const double a = alpha(arc.from, t - 1);
      if (a != kLogZero) alpha(arc.to, t) = log_add(alpha(arc.to, t), a + arc.log_prob);
    }
    for (Eigen::Index j = 0; j < n; ++j)
      if (alpha(j, t) != kLogZero) alpha(j, t) += ll(t, j);
  }
  double total = kLogZero;
  for (const auto& arc : g.arcs)
    if (arc.to < 0 && arc.from >= 0) {
      beta(arc.from, frames - 1) = log_add(beta(arc.from, frames - 1), arc.log_prob);
      total = log_add(total, alpha(arc.from, frames - 1) + arc.log_prob);
    }
  if (total == kLogZero && confined) return accumulate_utterance(set, scorer, u, -1, acc);
  if (total == kLogZero)
    throw Error("utterance " + u.name + ": no state path fits the audio (too few frames for the phone sequence)");
  for (Eigen::Index t = frames - 2; t >= 0; --t) {
    for (const auto& arc : g.arcs) {
      if (arc.from < 0 || arc.to < 0) continue;
      const double b = beta(arc.to, t + 1);
      if (b != kLogZero) beta(arc.from, t) = log_add(beta(arc.from, t), arc.log_prob + ll(t + 1, arc.to) + b);
    }
  }
  // Transition statistics: expected use of each arc, spread over the cells it is made of.
  for (const auto& arc : g.arcs) {
    double count = 0.0;
    if (arc.from < 0) {
      count = std::exp(arc.log_prob + ll(0, arc.to) + beta(arc.to, 0) - total);
    } else if (arc.to < 0) {
      count = std::exp(alpha(arc.from, frames - 1) + arc.log_prob - total);
    } else {
      for (Eigen::Index t = 0; t + 1 < frames; ++t) {
        const double a = alpha(arc.from, t);
        const double b = beta(arc.to, t + 1);
        if (a == kLogZero || b == kLogZero) continue;
        const double lp = a + arc.log_prob + ll(t + 1, arc.to) + b - total;
        if (lp > kMinLogPosterior) count += std::exp(lp);
      }
    }
    for (const TransitionRef& r : arc.refs) acc.transitions[r.matrix](r.row, r.col) += count;
  }
  // Output statistics: state occupancy split over the mixture components.
  std::vector<double> comp;
  Eigen::VectorXd x(set.dimension());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> feats = u.features;
  for (Eigen::Index t = 0; t < frames; ++t) {
    x = feats.row(t).transpose().cast<double>();
    for (Eigen::Index j = 0; j < n; ++j) {
      const double lg = alpha(j, t) + beta(j, t) - total;
      if (lg < kMinLogPosterior) continue;
      const int pdf = g.nodes[j].pdf;
      const double b = scorer.component_log_likelihoods(pdf, feats.row(t).data(), comp);
      for (std::size_t m = 0; m < comp.size(); ++m) {
        const double lp = lg + comp[m] - b;
        if (lp < kMinLogPosterior) continue;
        const double w = std::exp(lp);
        const auto mi = static_cast<Eigen::Index>(m);
        acc.occupancy[pdf][mi] += w;
        acc.sum[pdf].col(mi) += w * x;
        acc.sum_sq[pdf].col(mi) += w * x.cwiseAbs2();
      }
    }
  }
  acc.log_likelihood += total;
  acc.frames += frames;
  acc.utterances += 1;
}

// States seen in fewer frames keep their parameters (HERest's minimum occupancy).
constexpr double kMinStateOccupancy = 3.0;
constexpr double kMinComponentOccupancy = 1.0;
constexpr double kMinMixtureWeight = 1e-5;  // HTK's MINMIX

void apply_floor(const HmmSet& set, Gaussian& g) {
  if (set.variance_floor.size() == g.variance.size()) g.variance = g.variance.cwiseMax(set.variance_floor);
}

void update(HmmSet& set, const Accumulators& acc) {
  for (std::size_t s = 0; s < acc.occupancy.size(); ++s) {
    Gmm& gmm = set.state(static_cast<int>(s)).gmm;
    const double occ = acc.occupancy[s].sum();
    if (occ < kMinStateOccupancy) continue;
    for (int m = 0; m < gmm.size(); ++m) {
      const double om = acc.occupancy[s][m];
      gmm.weights[m] = std::max(om / occ, kMinMixtureWeight);
      if (om < kMinComponentOccupancy) continue;
      Gaussian& c = gmm.components[m];
      c.mean = acc.sum[s].col(m) / om;
      c.variance = (acc.sum_sq[s].col(m) / om - c.mean.cwiseAbs2()).cwiseMax(1e-12);
      apply_floor(set, c);
      c.update_gconst();
    }
    double wsum = 0.0;
    for (double w : gmm.weights) wsum += w;
    for (double& w : gmm.weights) w /= wsum;
  }
  for (std::size_t t = 0; t < acc.transitions.size(); ++t) {
    Eigen::MatrixXd& a = set.transition(static_cast<int>(t)).probs;
    for (Eigen::Index r = 0; r + 1 < a.rows(); ++r) {
      const double row = acc.transitions[t].row(r).sum();
      if (row > 0.0) a.row(r) = acc.transitions[t].row(r) / row;
    }
  }
}

int thread_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Fixed partition of the utterances: the sums are formed in the same order whatever
// the number of threads, so the trained model is bit-identical for any thread count.
constexpr std::size_t kBlockSize = 4;

Gaussian global_gaussian(const std::vector<TrainingUtterance>& data, int dim) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(dim), sum_sq = Eigen::VectorXd::Zero(dim);
  double n = 0.0;
  for (const TrainingUtterance& u : data) {
    if (u.features.cols() != dim)
      throw Error("utterance " + u.name + ": features have " + std::to_string(u.features.cols()) +
                  " dimensions, expected " + std::to_string(dim));
    const Eigen::MatrixXd f = u.features.cast<double>();
    sum += f.colwise().sum().transpose();
    sum_sq += f.cwiseAbs2().colwise().sum().transpose();
    n += static_cast<double>(f.rows());
  }
  if (n < 2.0) throw Error("training data: fewer than 2 frames of speech");
  Gaussian g;
  g.mean = sum / n;
  g.variance = (sum_sq / n - g.mean.cwiseAbs2()).cwiseMax(1e-12);
  g.update_gconst();
  return g;
}

}  // namespace

HmmSet flat_start(const std::vector<TrainingUtterance>& data, const TrainingOptions& options) {
  if (data.empty()) throw Error("training data: no utterances");
  const int dim = static_cast<int>(data.front().features.cols());
  if (dim <= 0) throw Error("utterance " + data.front().name + ": no features");
  std::set<std::string> names;
  for (const TrainingUtterance& u : data) {
    if (u.phones.empty()) throw Error("utterance " + u.name + ": the phone sequence is empty");
    names.insert(u.phones.begin(), u.phones.end());
  }
  names.erase(options.pauses.silence);
  const bool has_short_pause = names.erase(options.pauses.short_pause) > 0;
  std::vector<std::string> order{options.pauses.silence};
  if (has_short_pause) order.push_back(options.pauses.short_pause);
  order.insert(order.end(), names.begin(), names.end());

  HmmSet set(dim);
  set.pauses = options.pauses;
  const Gaussian global = global_gaussian(data, dim);
  set.variance_floor = options.variance_floor_fraction * global.variance;
  for (const std::string& name : order) {
    const bool sil = name == options.pauses.silence, sp = name == options.pauses.short_pause;
    const int emitting = sp ? 1 : 3;
    HmmModel m;
    m.name = name;
    for (int s = 0; s < emitting; ++s) m.states.push_back(set.add_state({Gmm{{1.0}, {global}}, ""}));
    m.transition = set.add_transition({left_to_right_transitions(emitting, sil, sp ? 0.3 : 0.0), ""});
    set.add_model(std::move(m));
  }
  return set;
}

ReestimationResult baum_welch_iteration(HmmSet& set, const std::vector<TrainingUtterance>& data, int threads,
                                        int segment_tolerance) {
  const GmmScorer scorer(set.pool_gmms());
  const std::size_t blocks = (data.size() + kBlockSize - 1) / kBlockSize;
  std::vector<Accumulators> partial(blocks, Accumulators(set));
  std::vector<std::exception_ptr> errors(blocks);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t b = next++; b < blocks; b = next++) {
      try {
        for (std::size_t u = b * kBlockSize; u < std::min(data.size(), (b + 1) * kBlockSize); ++u)
          accumulate_utterance(set, scorer, data[u], segment_tolerance, partial[b]);
      } catch (...) {
        errors[b] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    const int n = std::min(thread_count(threads), static_cast<int>(std::max<std::size_t>(blocks, 1)));
    for (int i = 1; i < n; ++i) pool.emplace_back(work);
    work();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  Accumulators total(set);
  for (const Accumulators& p : partial) total.add(p);
  update(set, total);
  ReestimationResult result{total.log_likelihood, total.frames, total.utterances, {}};
  for (const Eigen::VectorXd& occ : total.occupancy) result.state_occupancy.push_back(occ.sum());
  return result;
}

void viterbi_initialise(HmmSet& set, const std::vector<TrainingUtterance>& data, int iterations) {
  struct Segment {
    const TrainingUtterance* utt;
    int begin, end;
  };
  std::map<int, std::vector<Segment>> by_model;
  for (const TrainingUtterance& u : data) {
    if (u.segments.empty()) continue;
    if (u.segments.size() != u.phones.size())
      throw Error("utterance " + u.name + ": " + std::to_string(u.segments.size()) + " segments for " +
                  std::to_string(u.phones.size()) + " phones");
    for (std::size_t i = 0; i < u.phones.size(); ++i) {
      const auto [b, e] = u.segments[i];
      if (b < 0 || e > u.features.rows() || b >= e) {
        if (e > u.features.rows())
          throw Error("utterance " + u.name + ": label \"" + u.phones[i] + "\" ends at frame " + std::to_string(e) +
                      " but the audio has " + std::to_string(u.features.rows()) + " frames");
        continue;  // zero-length label: nothing to learn from
      }
      const int m = set.find(u.phones[i]);
      if (m < 0) throw Error("utterance " + u.name + ": phone \"" + u.phones[i] + "\" has no model");
      by_model[m].push_back({&u, b, e});
    }
  }
  for (auto& [m, segments] : by_model) {
    const HmmModel& model = set.model(m);
    const int n = model.emitting_count();
    const SequenceGraph g = build_sequence_graph(set, {{m, false}});
    // Start from a uniform segmentation, then re-segment with Viterbi.
    std::vector<std::vector<int>> paths;
    for (const Segment& s : segments) {
      std::vector<int> p(static_cast<std::size_t>(s.end - s.begin));
      for (int f = 0; f < s.end - s.begin; ++f) p[static_cast<std::size_t>(f)] = f * n / (s.end - s.begin);
      paths.push_back(std::move(p));
    }
    for (int it = 0; it <= iterations; ++it) {
      std::vector<Eigen::VectorXd> sum(n, Eigen::VectorXd::Zero(set.dimension())), sum_sq = sum;
      std::vector<double> count(static_cast<std::size_t>(n), 0.0);
      Eigen::MatrixXd trans = Eigen::MatrixXd::Zero(n + 2, n + 2);
      for (std::size_t k = 0; k < segments.size(); ++k) {
        const Segment& s = segments[k];
        const auto& p = paths[k];
        for (std::size_t f = 0; f < p.size(); ++f) {
          const Eigen::VectorXd x = s.utt->features.row(s.begin + static_cast<int>(f)).transpose().cast<double>();
          sum[p[f]] += x;
          sum_sq[p[f]] += x.cwiseAbs2();
          count[static_cast<std::size_t>(p[f])] += 1.0;
          trans(f == 0 ? 0 : p[f - 1] + 1, p[f] + 1) += 1.0;
        }
        trans(p.back() + 1, n + 1) += 1.0;
      }
      for (int s = 0; s < n; ++s) {
        if (count[static_cast<std::size_t>(s)] < kMinStateOccupancy) continue;
        Gaussian c;
        c.mean = sum[s] / count[static_cast<std::size_t>(s)];
        c.variance = (sum_sq[s] / count[static_cast<std::size_t>(s)] - c.mean.cwiseAbs2()).cwiseMax(1e-12);
        apply_floor(set, c);
        c.update_gconst();
        set.state(model.states[s]).gmm = Gmm{{1.0}, {c}};
      }
      Eigen::MatrixXd& a = set.transition(model.transition).probs;
      for (int r = 0; r <= n; ++r) {
        // Keep the prototype's arcs alive (a floor) so Viterbi can still use them.
        Eigen::RowVectorXd row = trans.row(r);
        for (int c = 0; c < n + 2; ++c)
          if (a(r, c) > 0.0) row[c] += 0.01;
        if (row.sum() > 0.0) a.row(r) = row / row.sum();
      }
      if (it == iterations) break;
      const GmmScorer scorer(set.pool_gmms());
      for (std::size_t k = 0; k < segments.size(); ++k) {
        const Segment& s = segments[k];
        if (s.end - s.begin < g.min_frames) continue;  // keep the uniform split
        const Eigen::MatrixXf x = s.utt->features.middleRows(s.begin, s.end - s.begin);
        const std::vector<int> nodes = viterbi_path(g, node_log_likelihoods(g, scorer, x), "segment");
        for (std::size_t f = 0; f < nodes.size(); ++f) paths[k][f] = g.nodes[static_cast<std::size_t>(nodes[f])].state;
      }
    }
  }
}

namespace {
// Viterbi segmentation with the current models becomes the "labels with times" of an
// HInit-style re-initialisation: sharper states than Baum-Welch from a flat start gives.
void realign_and_initialise(HmmSet& set, const std::vector<TrainingUtterance>& data, int threads) {
  std::vector<TrainingUtterance> aligned(data.size());
  std::vector<std::exception_ptr> errors(data.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < data.size(); i = next++) {
      try {
        const DecodedPath path = force_align_path(set, data[i].features, data[i].phones);
        aligned[i].name = data[i].name;
        aligned[i].features = data[i].features;
        for (const PhoneSegment& p : path.phones) {
          aligned[i].phones.push_back(set.model_name(p.model));
          aligned[i].segments.emplace_back(p.begin, p.end);
        }
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int i = 1; i < thread_count(threads); ++i) pool.emplace_back(work);
    work();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  viterbi_initialise(set, aligned);
}
}  // namespace

namespace {

// The recipe's schedule, shared by train_hmms and training_steps so a progress bar sized
// from one can never disagree with the other.
bool has_times(const std::vector<TrainingUtterance>& data) {
  return std::any_of(data.begin(), data.end(), [](const auto& u) { return !u.segments.empty(); });
}
std::vector<int> mixture_stages(const TrainingOptions& options) {
  std::vector<int> stages{1};
  while (stages.back() < options.mixtures) stages.push_back(std::min(stages.back() * 2, options.mixtures));
  return stages;
}
// Flat start needs a few more passes before the alignment settles; the realigned passes follow.
int stage_iterations(int mixtures, bool timed, const TrainingOptions& options) {
  return (mixtures == 1 && !timed) ? options.iterations + 2 : options.iterations;
}
bool stage_realigns(int mixtures, bool timed, const TrainingOptions& options) {
  return mixtures == 1 && !timed && options.realign;
}

}  // namespace

int training_steps(const std::vector<TrainingUtterance>& data, const TrainingOptions& options) {
  const bool timed = has_times(data);
  int steps = 0;
  for (int mixtures : mixture_stages(options))
    steps += stage_iterations(mixtures, timed, options) + (stage_realigns(mixtures, timed, options) ? options.iterations : 0);
  return steps;
}

HmmSet train_hmms(const std::vector<TrainingUtterance>& data, const TrainingOptions& options) {
  if (options.mixtures < 1) throw Error("--mixtures must be at least 1");
  if (options.iterations < 1) throw Error("--iterations must be at least 1");
  HmmSet set = flat_start(data, options);
  const bool timed = has_times(data);
  if (timed) viterbi_initialise(set, data);
  const std::vector<int> stages = mixture_stages(options);
  std::vector<double> occupancy;  // per state, from the last iteration
  for (int mixtures : stages) {
    if (mixtures > 1)
      for (std::size_t s = 0; s < set.states().size(); ++s) {
        Gmm& gmm = set.state(static_cast<int>(s)).gmm;
        int target = mixtures;
        if (options.min_frames_per_component > 0 && s < occupancy.size())
          target = std::clamp(static_cast<int>(occupancy[s] / options.min_frames_per_component), gmm.size(), mixtures);
        split_mixtures(gmm, target);
      }
    const int iterations = stage_iterations(mixtures, timed, options);
    const bool realign = stage_realigns(mixtures, timed, options);
    for (int it = 1; it <= iterations + (realign ? options.iterations : 0); ++it) {
      if (realign && it == iterations + 1) realign_and_initialise(set, data, options.threads);
      const auto t0 = std::chrono::steady_clock::now();
      const ReestimationResult r = baum_welch_iteration(set, data, options.threads, options.segment_tolerance);
      occupancy = r.state_occupancy;
      if (options.progress) {
        IterationReport rep;
        rep.stage = mixtures > 1 ? "mixtures" : timed ? "viterbi-init" : it > iterations ? "realigned" : "flat-start";
        rep.mixtures = mixtures;
        rep.iteration = it;
        rep.iterations = iterations + (realign ? options.iterations : 0);
        rep.log_likelihood_per_frame = r.log_likelihood / static_cast<double>(std::max(1L, r.frames));
        rep.frames = r.frames;
        rep.utterances = r.utterances;
        rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        options.progress(rep);
      }
    }
  }
  return set;
}

}  // namespace speechface::hmm

#include "face/lip_closure.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <Eigen/SVD>
#include <limits>
#include <set>

#include "core/error.h"
#include "core/parallel.h"

namespace speechface::face {

namespace {
constexpr int kMinInstances = 5;         // of a phone, before its closing is believed
constexpr double kShutShare = 0.8;       // of its instances shut at their middle

Eigen::Index marker_index(const PcaFaceBasis& pca, const char* name) {
  for (std::size_t i = 0; i < pca.marker_names.size(); ++i)
    if (pca.marker_names[i] == name) return static_cast<Eigen::Index>(i);
  return -1;
}

// The smallest change of `w` (in the PCA space, whose orthonormal basis makes it the smallest
// change of the markers too) that brings the opening to `target`: the opening is linear in w.
Eigen::VectorXd closing_step(const LipGap& gap, const Eigen::VectorXd& w, double target) {
  const Eigen::VectorXd gradient = gap.per_weight.transpose() * gap.axis;
  const double excess = gap.opening(w) - target, norm2 = gradient.squaredNorm();
  if (excess <= 0.0 || norm2 <= 0.0) return Eigen::VectorXd::Zero(w.size());
  return -excess / norm2 * gradient;
}
}  // namespace

LipGap::LipGap(const PcaFaceBasis& pca) {
  upper = marker_index(pca, "lip_upper"), lower = marker_index(pca, "lip_lower");
  if (upper < 0 || lower < 0 || pca.num_components() == 0) return;
  offset = pca.base.segment(3 * upper, 3) - pca.base.segment(3 * lower, 3);
  per_weight = pca.components.middleRows(3 * upper, 3) - pca.components.middleRows(3 * lower, 3);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(per_weight, Eigen::ComputeFullU);
  axis = svd.matrixU().col(0);
  if (axis.dot(per_weight.col(0)) < 0.0) axis = -axis;
}

LipClosure learn_lip_closure(const PcaFaceBasis& pca, const std::vector<AlignedUtterance>& aligned,
                             const std::vector<Eigen::MatrixXd>& markers, const std::vector<std::string>& silence_phones,
                             const LipClosureOptions& options) {
  if (aligned.size() != markers.size()) throw Error("lip closure: utterances and markers differ in number");
  LipClosure out;
  const LipGap gap(pca);
  if (!gap.known()) return out;
  const double base_opening = gap.opening_of(pca.base);
  const std::set<std::string> silence(silence_phones.begin(), silence_phones.end());
  std::map<std::string, std::vector<double>> middle_gaps;  // per phone: each instance's narrowest middle frame
  for (std::size_t u = 0; u < aligned.size(); ++u) {
    const Eigen::Index frames = std::min<Eigen::Index>(markers[u].rows(), static_cast<Eigen::Index>(aligned[u].phone.size()));
    const std::vector<Segment> segments = segment_frames(aligned[u].phone, aligned[u].state);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const Segment& s = segments[i];
      if (silence.count(s.phone) || s.end > frames) continue;
      // Between two speech phones only: next to a pause the lips may be shut because the
      // pause shuts them (a word-initial h still at rest), not because of the phone.
      if (i == 0 || i + 1 == segments.size() || silence.count(segments[i - 1].phone) || silence.count(segments[i + 1].phone))
        continue;
      const int length = s.end - s.begin;
      const int from = s.begin + length / 3, to = std::max(from + 1, s.end - length / 3);
      double narrowest = std::numeric_limits<double>::infinity();
      for (int t = from; t < to; ++t)
        narrowest = std::min(narrowest, gap.opening_of(markers[u].row(t).transpose()));
      if (std::isfinite(narrowest)) middle_gaps[s.phone].push_back(narrowest);
    }
  }
  std::vector<double> shut_gaps;
  for (const auto& [phone, gaps] : middle_gaps) {
    const auto shut = std::count_if(gaps.begin(), gaps.end(), [&](double g) { return g <= base_opening + options.shut_margin_mm; });
    if (static_cast<int>(gaps.size()) < kMinInstances || static_cast<double>(shut) < kShutShare * static_cast<double>(gaps.size()))
      continue;
    out.phones.push_back(phone);
    shut_gaps.insert(shut_gaps.end(), gaps.begin(), gaps.end());
  }
  if (out.phones.empty()) return out;
  std::nth_element(shut_gaps.begin(), shut_gaps.begin() + static_cast<long>(shut_gaps.size() / 2), shut_gaps.end());
  out.opening_mm = shut_gaps[shut_gaps.size() / 2];
  return out;
}

void close_lips(const LipClosure& closure, const LipGap& gap, const std::vector<std::string>& phone,
                Eigen::MatrixXd& weights) {
  if (closure.phones.empty() || !gap.known()) return;
  if (static_cast<Eigen::Index>(phone.size()) != weights.rows())
    throw Error("lip closure: " + std::to_string(phone.size()) + " phone labels for " + std::to_string(weights.rows()) +
                " frames of face parameters");
  if (gap.per_weight.cols() != weights.cols())
    throw Error("lip closure: the lip gap has " + std::to_string(gap.per_weight.cols()) + " components, the face parameters " +
                std::to_string(weights.cols()));
  const std::set<std::string> closing(closure.phones.begin(), closure.phones.end());
  const int n = static_cast<int>(phone.size()), taper = closure.taper_frames;
  for (int b = 0; b < n;) {
    int e = b + 1;
    while (e < n && phone[static_cast<std::size_t>(e)] == phone[static_cast<std::size_t>(b)]) ++e;
    if (closing.count(phone[static_cast<std::size_t>(b)])) {
      int narrowest = b;
      for (int t = b; t < e; ++t)
        if (gap.opening(weights.row(t).transpose()) < gap.opening(weights.row(narrowest).transpose())) narrowest = t;
      const Eigen::VectorXd step = closing_step(gap, weights.row(narrowest).transpose(), closure.opening_mm);
      if (step.squaredNorm() > 0.0) {
        // Held over the run's middle half (and its narrowest frame), faded out by a raised
        // cosine over `taper` frames each side, so the face never jumps.
        const int quarter = (e - b) / 4;
        const int hold_from = std::min(narrowest, b + quarter), hold_to = std::max(narrowest, e - 1 - quarter);
        for (int t = std::max(0, hold_from - taper); t <= std::min(n - 1, hold_to + taper); ++t) {
          const int away = t < hold_from ? hold_from - t : t > hold_to ? t - hold_to : 0;
          const double share = away == 0 ? 1.0 : 0.5 * (1.0 + std::cos(M_PI * away / (taper + 1)));
          weights.row(t) += share * step.transpose();
        }
      }
    }
    b = e;
  }
}

LipClosure choose_lip_closure(const PcaFaceBasis& pca, const std::vector<AlignedUtterance>& aligned,
                              const std::vector<Eigen::MatrixXd>& markers, const MappingOptions& mapping, Method method,
                              const GenerationTrainingOptions& generation, const ClosureSelection& options) {
  LipClosure learned = learn_lip_closure(pca, aligned, markers, mapping.silence_phones);
  const LipGap gap(pca);
  const int k = std::min<int>(options.folds, static_cast<int>(aligned.size()));
  if (learned.phones.empty() || !gap.known() || k < 2) return {};

  std::vector<int> tapers{-1};
  tapers.insert(tapers.end(), options.tapers.begin(), options.tapers.end());
  struct Sums {
    ErrorSum error, closure;
  };
  std::vector<std::vector<Sums>> per_fold(static_cast<std::size_t>(k), std::vector<Sums>(tapers.size()));
  parallel_for(static_cast<std::size_t>(k), options.threads, [&](std::size_t fold) {
    std::vector<AlignedUtterance> train;
    std::vector<std::size_t> held_out;
    for (std::size_t u = 0; u < aligned.size(); ++u)
      (u % static_cast<std::size_t>(k) == fold ? held_out.push_back(u) : train.push_back(aligned[u]));
    std::vector<Eigen::MatrixXd> train_markers;
    for (std::size_t u = 0; u < aligned.size(); ++u)
      if (u % static_cast<std::size_t>(k) != fold) train_markers.push_back(markers[u]);
    // What closes, learned like the rest from the other folds only.
    LipClosure fold_closure = learn_lip_closure(pca, train, train_markers, mapping.silence_phones);
    MappingTables tables = train_mapping(train, mapping);
    if (uses_generation_means(method))
      for (BackoffLevel level : {BackoffLevel::v, BackoffLevel::sv, BackoffLevel::psv})
        train_generation_means(tables, level, train, generation);
    for (std::size_t u : held_out) {
      const EvalUtterance utterance{std::to_string(u), markers[u], aligned[u].phone, aligned[u].state};
      const Eigen::MatrixXd plain = synthesize(tables, utterance.phone, utterance.state, method);
      for (std::size_t c = 0; c < tapers.size(); ++c) {
        Eigen::MatrixXd weights = plain;
        if (tapers[c] >= 0) {
          fold_closure.taper_frames = tapers[c];
          close_lips(fold_closure, gap, utterance.phone, weights);
        }
        per_fold[fold][c].error.add(marker_error(pca, utterance.markers, weights));
        per_fold[fold][c].closure.add(lip_closure_error(pca, tables, utterance, weights));
      }
    }
  });
  LipClosure out = learned;
  out.folds = k;
  const ClosureCandidate* best = nullptr;
  for (std::size_t c = 0; c < tapers.size(); ++c) {
    Sums pooled;
    for (const std::vector<Sums>& fold : per_fold) pooled.error.add(fold[c].error), pooled.closure.add(fold[c].closure);
    out.candidates.push_back({tapers[c], pooled.error.mean(), pooled.closure.count > 0 ? pooled.closure.mean() : -1.0});
  }
  for (const ClosureCandidate& c : out.candidates)
    if (!best || c.error_mm < best->error_mm) best = &c;
  if (best->taper_frames < 0) {
    out.phones.clear();  // held-out E says the tables' own lips are better: no closure
    out.opening_mm = 0;
  } else {
    out.taper_frames = best->taper_frames;
  }
  return out;
}

}  // namespace speechface::face

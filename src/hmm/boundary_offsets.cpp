#include "hmm/boundary_offsets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "core/parallel.h"
#include "hmm/sequence_graph.h"

namespace speechface::hmm {

namespace {

constexpr double kUnitsPerMs = 1e4;  // HTK label units of 100 ns
constexpr int kFolds = 5;

struct Sums {
  double sum = 0.0;
  int count = 0;
};

BoundaryOffsets means_of(const std::vector<BoundaryError>& errors, double shrinkage, double outlier_ms,
                         int skip_fold) {
  std::map<std::string, Sums> phone, after_silence, after_speech;
  std::map<std::pair<std::string, std::string>, Sums> pair;
  auto add = [](Sums& s, double e) { s.sum += e, ++s.count; };
  for (const BoundaryError& e : errors) {
    if (e.utterance % kFolds == skip_fold) continue;
    if (outlier_ms > 0 && std::abs(e.error_ms) > outlier_ms) continue;
    add(phone[e.phone], e.error_ms);
    add((e.after_silence ? after_silence : after_speech)[e.phone], e.error_ms);
    add(pair[{e.phone, e.left}], e.error_ms);
  }
  auto mean = [](const Sums& s) { return BoundaryOffsets::Mean{s.sum / s.count, s.count}; };
  BoundaryOffsets out;
  out.shrinkage = shrinkage;
  out.outlier_ms = outlier_ms;
  for (const auto& [name, s] : phone) out.phones[name].all = mean(s);
  for (const auto& [name, s] : after_silence) out.phones[name].after_silence = mean(s);
  for (const auto& [name, s] : after_speech) out.phones[name].after_speech = mean(s);
  for (const auto& [key, s] : pair) out.phones[key.first].after[key.second] = mean(s);
  return out;
}

BoundaryOffsets::Mean mean_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("mean_ms") || !j.contains("count") || !j["mean_ms"].is_number() ||
      !j["count"].is_number_integer() || j["count"].get<int>() < 1)
    throw Error(where + ": expected {\"mean_ms\": number, \"count\": integer >= 1}");
  return {j["mean_ms"].get<double>(), j["count"].get<int>()};
}

nlohmann::json mean_to_json(const BoundaryOffsets::Mean& m) { return {{"mean_ms", m.mean_ms}, {"count", m.count}}; }

BoundaryScore score_boundaries(const std::vector<BoundaryError>& errors, const BoundaryOffsets& offsets = {}) {
  BoundaryScore out;
  if (errors.empty()) return out;
  for (const BoundaryError& e : errors) {
    const double residual = std::abs(e.error_ms - offsets.offset_ms(e.left, e.phone, e.after_silence));
    out.mean_abs_ms += residual;
    out.within_20ms += residual <= 20.0 ? 1.0 : 0.0;
  }
  out.mean_abs_ms /= static_cast<double>(errors.size());
  out.within_20ms /= static_cast<double>(errors.size());
  return out;
}

}  // namespace

double BoundaryOffsets::offset_ms(const std::string& left, const std::string& phone, bool after_silence) const {
  const auto p = phones.find(phone);
  if (p == phones.end()) return 0.0;
  // Each level's mean, pulled toward the level above by `shrinkage` pseudo-starts (a level
  // with no starts is the one above, also when shrinkage is 0).
  auto shrunk = [this](const Mean& m, double toward) {
    return m.count == 0 ? toward : (m.mean_ms * m.count + shrinkage * toward) / (m.count + shrinkage);
  };
  const double base = shrunk(p->second.all, 0.0);
  const double side = shrunk(after_silence ? p->second.after_silence : p->second.after_speech, base);
  const auto q = p->second.after.find(left);
  return q == p->second.after.end() ? side : shrunk(q->second, side);
}

nlohmann::json BoundaryOffsets::to_json() const {
  nlohmann::json j = {{"format", "speechface-boundary-offsets 1"}, {"shrinkage", shrinkage}};
  if (outlier_ms > 0) j["outlier_ms"] = outlier_ms;
  nlohmann::json& by_phone = j["phones"] = nlohmann::json::object();
  for (const auto& [name, p] : phones) {
    nlohmann::json entry = mean_to_json(p.all);
    if (p.after_silence.count > 0) entry["after_silence"] = mean_to_json(p.after_silence);
    if (p.after_speech.count > 0) entry["after_speech"] = mean_to_json(p.after_speech);
    nlohmann::json& after = entry["after"] = nlohmann::json::object();
    for (const auto& [left, m] : p.after) after[left] = mean_to_json(m);
    by_phone[name] = std::move(entry);
  }
  return j;
}

BoundaryOffsets BoundaryOffsets::from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || j.value("format", std::string()) != "speechface-boundary-offsets 1")
    throw Error(where + ": expected \"format\": \"speechface-boundary-offsets 1\"");
  if (!j.contains("shrinkage") || !j["shrinkage"].is_number() || j["shrinkage"].get<double>() < 0)
    throw Error(where + ": expected \"shrinkage\": a number >= 0");
  if (!j.contains("phones") || !j["phones"].is_object()) throw Error(where + ": expected \"phones\": an object");
  if (j.contains("outlier_ms") && (!j["outlier_ms"].is_number() || j["outlier_ms"].get<double>() <= 0))
    throw Error(where + ": expected \"outlier_ms\": a number > 0");
  BoundaryOffsets out;
  out.shrinkage = j["shrinkage"].get<double>();
  out.outlier_ms = j.value("outlier_ms", 0.0);
  for (const auto& [name, entry] : j["phones"].items()) {
    const std::string at = where + ": phones." + name;
    Phone& p = out.phones[name];
    p.all = mean_from_json(entry, at);
    // Files from before the split have neither side: both then fall back to the phone.
    if (entry.contains("after_silence")) p.after_silence = mean_from_json(entry["after_silence"], at + ".after_silence");
    if (entry.contains("after_speech")) p.after_speech = mean_from_json(entry["after_speech"], at + ".after_speech");
    if (!entry.contains("after")) continue;
    if (!entry["after"].is_object()) throw Error(at + ".after: expected an object");
    for (const auto& [left, m] : entry["after"].items()) p.after[left] = mean_from_json(m, at + ".after." + left);
  }
  return out;
}

std::vector<BoundaryError> boundary_errors(const HmmSet& set, const std::vector<TrainingUtterance>& data,
                                           int threads) {
  std::vector<std::vector<BoundaryError>> per(data.size());
  const int sil = set.silence_model(), pause = set.short_pause_model();
  parallel_for(data.size(), threads, [&](std::size_t i) {
    const TrainingUtterance& u = data[i];
    if (u.label_starts.size() != u.phones.size() || u.phones.empty()) return;
    DecodedPath path;
    try {
      path = force_align_path(set, u.features, u.phones);
    } catch (const Error& e) {
      throw Error(u.name + ": " + e.what());
    }
    const int frames = static_cast<int>(u.features.rows());
    // The path holds the labelled phones in order, less a skipped tee pause, plus an
    // optional silence at an end: pair them by model.
    std::size_t s = 0, l = 0;
    while (s < path.phones.size() && l < u.phones.size()) {
      const int m = phone_model(set, u.phones[l]);
      const PhoneSegment& seg = path.phones[s];
      if (seg.model != m) {
        if (m == sil || m == pause) ++l;
        else if (seg.model == sil) ++s;
        else break;  // cannot happen for a forced path; measure nothing more of it
        continue;
      }
      if (s > 0 && u.label_starts[l] > 0) {
        const double aligned_ms = static_cast<double>(label_time_at_frame(seg.begin, frames)) / kUnitsPerMs;
        const int left = path.phones[s - 1].model;
        per[i].push_back({static_cast<int>(i), set.model_name(left), set.model_name(m),
                          aligned_ms - static_cast<double>(u.label_starts[l]) / kUnitsPerMs,
                          set.is_pause(left)});
      }
      ++s, ++l;
    }
  });
  std::vector<BoundaryError> out;
  for (auto& v : per) out.insert(out.end(), v.begin(), v.end());
  return out;
}

BoundaryOffsets fit_boundary_offsets(const std::vector<BoundaryError>& errors, const std::vector<double>& shrinkages,
                                     const std::vector<double>& outlier_limits) {
  if (errors.empty() || shrinkages.empty() || outlier_limits.empty()) return {};
  double best_error = std::numeric_limits<double>::infinity(), best_k = shrinkages.front(),
         best_limit = outlier_limits.front();
  for (double limit : outlier_limits)
    for (double k : shrinkages) {
      double total = 0.0;
      for (int fold = 0; fold < kFolds; ++fold) {
        const BoundaryOffsets fitted = means_of(errors, k, limit, fold);
        for (const BoundaryError& e : errors)
          if (e.utterance % kFolds == fold)
            total += std::abs(e.error_ms - fitted.offset_ms(e.left, e.phone, e.after_silence));
      }
      if (total < best_error) best_error = total, best_k = k, best_limit = limit;
    }
  return means_of(errors, best_k, best_limit, -1);
}

BoundaryFitReport report_fit(const std::vector<BoundaryError>& errors, const BoundaryOffsets& offsets) {
  return {errors.size(), offsets.shrinkage, offsets.outlier_ms, score_boundaries(errors),
          score_boundaries(errors, offsets)};
}

nlohmann::json BoundaryFitReport::to_json() const {
  return {{"phone_starts", starts},
          {"shrinkage", shrinkage},
          {"outlier_ms", outlier_ms},
          {"mean_abs_error_ms", before.mean_abs_ms},
          {"mean_abs_error_ms_with_offsets", after.mean_abs_ms},
          {"within_20ms", before.within_20ms},
          {"within_20ms_with_offsets", after.within_20ms}};
}

std::string BoundaryFitReport::summary() const {
  char limit[48] = "none";
  if (outlier_ms > 0) std::snprintf(limit, sizeof limit, "%.0f ms", outlier_ms);
  char line[280];
  std::snprintf(line, sizeof line,
                "offsets from %zu phone starts (shrinkage %.0f, outlier limit %s, by 5-fold cross-validation): "
                "mean |error| %.1f -> %.1f ms, within 20 ms %.1f -> %.1f %% on them",
                starts, shrinkage, limit, before.mean_abs_ms, after.mean_abs_ms, 100.0 * before.within_20ms,
                100.0 * after.within_20ms);
  return line;
}

std::vector<Label> path_labels(const HmmSet& set, const DecodedPath& path, bool states,
                               const BoundaryOffsets& offsets) {
  const int frames = static_cast<int>(path.frames.size());
  auto at = [frames](int frame) { return static_cast<double>(label_time_at_frame(frame, frames)); };
  // Phone starts at the frames' times, then moved; each moves at most 40 % into either
  // neighbouring phone, so two moves never meet.
  const std::size_t n = path.phones.size();
  std::vector<double> start(n + 1), moved(n + 1);
  for (std::size_t p = 0; p < n; ++p) start[p] = at(path.phones[p].begin);
  start[n] = n == 0 ? 0.0 : at(path.phones.back().end);
  moved = start;
  if (!offsets.empty())
    for (std::size_t p = 1; p < n; ++p) {
      const int left = path.phones[p - 1].model;
      const double shift = offsets.offset_ms(set.model_name(left), set.model_name(path.phones[p].model),
                                             set.is_pause(left));
      moved[p] = std::clamp(start[p] - shift * kUnitsPerMs, start[p] - 0.4 * (start[p] - start[p - 1]),
                            start[p] + 0.4 * (start[p + 1] - start[p]));
    }
  // A time inside phone p, stretched with its moved ends.
  auto stretched = [&](std::size_t p, int frame) {
    const double span = start[p + 1] - start[p];
    const double f = span > 0 ? (at(frame) - start[p]) / span : 0.0;
    return static_cast<int64_t>(std::llround(moved[p] + f * (moved[p + 1] - moved[p])));
  };
  std::vector<Label> out;
  for (std::size_t p = 0; p < n; ++p) {
    const PhoneSegment& seg = path.phones[p];
    const std::string& name = set.model_name(seg.model);
    if (!states) {
      out.push_back({stretched(p, seg.begin), stretched(p, seg.end), name, -1});
      continue;
    }
    for (int t = seg.begin; t < seg.end; ++t) {
      const int s = path.frames[static_cast<std::size_t>(t)].state;
      if (t == seg.begin || path.frames[static_cast<std::size_t>(t - 1)].state != s)
        out.push_back({stretched(p, t), stretched(p, t + 1), name, s});
      else
        out.back().end = stretched(p, t + 1);
    }
  }
  return out;
}

}  // namespace speechface::hmm

#include "face/model_file.h"

#include <cmath>
#include <array>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/file.h"
#include "face/synthesis.h"
#include "core/error.h"

namespace speechface::face {

using nlohmann::json;
using ordered = nlohmann::ordered_json;  // written in the documented order: format first

namespace {

ordered vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

ordered stats_json(const ParameterStats& s) {
  ordered j = {{"count", s.count}, {"mean", vector_json(s.mean)}, {"variance", vector_json(s.variance)}};
  if (s.generation_mean.size()) j["generation_mean"] = vector_json(s.generation_mean);
  return j;
}

ordered table_json(const std::map<ContextKey, ParameterStats>& table) {
  ordered rows = ordered::array();
  for (const auto& [key, stats] : table) {
    ordered row = {{"phone", key.phone}, {"state", key.state}};
    if (key.prev_viseme >= 0) row["prev"] = key.prev_viseme;
    if (key.next_viseme >= 0) row["next"] = key.next_viseme;
    row.update(stats_json(stats));
    rows.push_back(std::move(row));
  }
  return rows;
}

// Reading: every access names the field, so an error says where the file is wrong.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw Error(source_ + ": " + field + ": " + what);
  }
  const json& field(const json& object, const std::string& key, const std::string& where) const {
    if (!object.is_object()) fail(where, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(join(where, key), "missing");
    return *it;
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number");
    const double v = j.get<double>();
    // Marker coordinates and weights are mm, variances mm^2: 1e12 is far beyond any face,
    // and keeps every product the synthesis forms finite.
    if (!std::isfinite(v) || std::abs(v) > 1e12) fail(where, "expected a finite number within +-1e12");
    return v;
  }
  long integer(const json& j, const std::string& where, long min, long max) const {
    if (!j.is_number_integer()) fail(where, "expected an integer");
    const long v = j.get<long>();
    if (v < min || v > max) fail(where, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + std::to_string(v));
    return v;
  }
  std::string text(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "expected a string");
    return j.get<std::string>();
  }
  Eigen::VectorXd vector(const json& j, const std::string& where, long size) const {
    if (!j.is_array()) fail(where, "expected an array of numbers");
    if (size >= 0 && static_cast<long>(j.size()) != size)
      fail(where, "expected " + std::to_string(size) + " numbers, got " + std::to_string(j.size()));
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = number(j[i], index(where, i));
    return v;
  }
  std::vector<std::string> strings(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "expected an array of strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(text(j[i], index(where, i)));
    return out;
  }
  static std::string join(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }
  static std::string index(const std::string& where, std::size_t i) { return where + "[" + std::to_string(i) + "]"; }

 private:
  std::string source_;
};

ParameterStats read_stats(const Reader& r, const json& j, const std::string& where, long dim) {
  ParameterStats s;
  s.count = static_cast<int>(r.integer(r.field(j, "count", where), Reader::join(where, "count"), 0, 2147483647L));
  s.mean = r.vector(r.field(j, "mean", where), Reader::join(where, "mean"), dim);
  s.variance = r.vector(r.field(j, "variance", where), Reader::join(where, "variance"), dim);
  if ((s.variance.array() <= 0).any()) r.fail(Reader::join(where, "variance"), "expected positive variances");
  if (j.contains("generation_mean"))  // optional: models trained without MGE have none
    s.generation_mean = r.vector(j.at("generation_mean"), Reader::join(where, "generation_mean"), dim);
  return s;
}

std::map<ContextKey, ParameterStats> read_table(const Reader& r, const json& mapping, const std::string& name,
                                                bool has_prev, bool has_next, long dim) {
  const std::string where = "mapping." + name;
  const json& rows = r.field(mapping, name, "mapping");
  if (!rows.is_array()) r.fail(where, "expected an array of table entries");
  std::map<ContextKey, ParameterStats> table;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string at = Reader::index(where, i);
    ContextKey key;
    key.phone = r.text(r.field(rows[i], "phone", at), at + ".phone");
    key.state = static_cast<int>(r.integer(r.field(rows[i], "state", at), at + ".state", 0, 1000));
    if (has_prev) key.prev_viseme = static_cast<int>(r.integer(r.field(rows[i], "prev", at), at + ".prev", 0, kVisemeClasses - 1));
    if (has_next) key.next_viseme = static_cast<int>(r.integer(r.field(rows[i], "next", at), at + ".next", 0, kVisemeClasses - 1));
    if (table.count(key)) r.fail(at, "the same context appears twice in the table");
    table[key] = read_stats(r, rows[i], at, dim);
  }
  return table;
}

}  // namespace

std::string face_model_to_json(const FaceModelFile& model) {
  const PcaFaceBasis& p = model.pca;
  const MappingTables& t = model.tables;
  ordered components = ordered::array();
  for (int q = 0; q < p.num_components(); ++q) components.push_back(vector_json(p.components.col(q)));
  ordered states = ordered::array();
  for (const auto& [key, mean] : t.visemes.pca1_mean)
    states.push_back({{"phone", key.first}, {"state", key.second}, {"pca1", mean}, {"class", t.visemes.of(key.first, key.second)}});
  ordered j = {
      {"format", kFaceFormat},
      {"version", kFaceFormatVersion},
      {"frame_rate", model.frame_rate},
      {"units", model.units},
      {"markers", p.marker_names},
      {"training", {{"utterances", model.training_utterances}, {"frames", model.training_frames}}},
      {"pca",
       {{"base", vector_json(p.base)},
        {"components", components},
        {"eigenvalues", vector_json(p.eigenvalues)},
        {"contribution", p.contribution},
        {"weight_min", vector_json(p.weight_min)},
        {"weight_max", vector_json(p.weight_max)},
        {"subsample", model.pca_subsample},
        {"training_frames", p.training_frames}}},
      {"visemes",
       {{"rule", to_string(t.visemes.rule)},
        {"thresholds", {t.visemes.thresholds[0], t.visemes.thresholds[1]}},
        {"states", states}}},
      {"mapping",
       {{"silence_phones", t.silence_phones},
        {"silence", to_string(t.silence)},
        {"min_count", t.min_count},
        {"streams", {"static", "delta", "delta-delta"}},
        {"v", table_json(t.v)},
        {"sv", table_json(t.sv)},
        {"psv", table_json(t.psv)},
        {"fallback", stats_json(t.fallback)}}},
  };
  // Optional keys (version 1 stays readable both ways): absent in models trained before them.
  if (t.shrinkage > 0) j["mapping"]["shrinkage"] = t.shrinkage;
  if (!t.method_shrinkage.empty()) j["mapping"]["method_shrinkage"] = t.method_shrinkage;
  if (!model.selection.method.empty()) {
    const MethodSelection& s = model.selection;
    ordered rows = ordered::array();
    for (const CvCandidate& c : s.candidates)
      rows.push_back({{"method", c.method}, {"shrinkage", c.shrinkage}, {"ridge", c.ridge},
                      {"error_mm", c.error_mm}, {"closure_mm", c.closure_mm}});
    j["selection"] = {{"method", s.method}, {"shrinkage", s.shrinkage}, {"ridge", s.ridge},
                      {"folds", s.folds},   {"error_mm", s.error_mm},   {"closure_mm", s.closure_mm},
                      {"candidates", rows}};
  }
  const LipClosure& c = model.closure;
  if (!c.phones.empty() || !c.candidates.empty()) {
    ordered rows = ordered::array();
    for (const ClosureCandidate& k : c.candidates)
      rows.push_back({{"taper_frames", k.taper_frames}, {"error_mm", k.error_mm}, {"closure_mm", k.closure_mm}});
    j["closure"] = {{"phones", c.phones}, {"opening_mm", c.opening_mm}, {"taper_frames", c.taper_frames},
                    {"folds", c.folds},   {"candidates", rows}};
  }
  return j.dump(1) + "\n";
}

FaceModelFile face_model_from_json(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(source + ": not valid JSON (at byte " + std::to_string(e.byte) + "): " + e.what());
  } catch (const json::exception& e) {  // e.g. a number too large for a double (1e999999)
    throw Error(source + ": not readable JSON: " + e.what());
  }
  const Reader r(source);
  if (!j.is_object()) r.fail("(top level)", "expected a JSON object");
  if (r.text(r.field(j, "format", ""), "format") != kFaceFormat)
    r.fail("format", std::string("expected \"") + kFaceFormat + "\" (is this a speechface face model?)");
  const long version = r.integer(r.field(j, "version", ""), "version", 0, 1L << 30);
  if (version != kFaceFormatVersion)
    r.fail("version", "this speechface reads version " + std::to_string(kFaceFormatVersion) + ", the file is version " +
                          std::to_string(version));

  FaceModelFile m;
  m.frame_rate = r.number(r.field(j, "frame_rate", ""), "frame_rate");
  if (!(m.frame_rate > 0)) r.fail("frame_rate", "expected a positive rate");
  m.units = r.text(r.field(j, "units", ""), "units");
  const json& training = r.field(j, "training", "");
  m.training_utterances = static_cast<int>(r.integer(r.field(training, "utterances", "training"), "training.utterances", 0, 1L << 30));
  m.training_frames = r.integer(r.field(training, "frames", "training"), "training.frames", 0, 1L << 40);

  // PCA: sizes follow from the base (3N) and the number of components (K).
  PcaFaceBasis& p = m.pca;
  const json& pca = r.field(j, "pca", "");
  p.base = r.vector(r.field(pca, "base", "pca"), "pca.base", -1);
  const long dim = static_cast<long>(p.base.size());
  if (dim == 0 || dim % 3 != 0) r.fail("pca.base", "expected 3 numbers per marker, got " + std::to_string(dim));
  p.marker_names = r.strings(r.field(j, "markers", ""), "markers");
  if (!p.marker_names.empty() && static_cast<long>(p.marker_names.size()) * 3 != dim)
    r.fail("markers", "expected " + std::to_string(dim / 3) + " names (pca.base has that many markers), got " +
                          std::to_string(p.marker_names.size()));
  const json& comps = r.field(pca, "components", "pca");
  if (!comps.is_array() || comps.empty() || static_cast<long>(comps.size()) > dim)
    r.fail("pca.components", "expected 1 to " + std::to_string(dim) + " component arrays");
  const long k = static_cast<long>(comps.size());
  p.components.resize(dim, k);
  for (long q = 0; q < k; ++q)
    p.components.col(q) = r.vector(comps[static_cast<std::size_t>(q)], Reader::index("pca.components", static_cast<std::size_t>(q)), dim);
  const Eigen::MatrixXd gram = p.components.transpose() * p.components;
  if ((gram - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff() > 1e-6)
    r.fail("pca.components", "expected orthonormal components");
  p.eigenvalues = r.vector(r.field(pca, "eigenvalues", "pca"), "pca.eigenvalues", dim);
  const Eigen::VectorXd contribution = r.vector(r.field(pca, "contribution", "pca"), "pca.contribution", k);
  p.contribution.assign(contribution.data(), contribution.data() + k);
  // PCA writes eigenvalues in descending order and contribution = eigenvalue / their sum
  // (face/pca.cpp): a file that says otherwise was edited or damaged.
  const double scale = std::max(1e-300, p.eigenvalues.cwiseAbs().maxCoeff());
  for (long i = 1; i < dim; ++i)
    if (p.eigenvalues(i) > p.eigenvalues(i - 1) + 1e-9 * scale)
      r.fail(Reader::index("pca.eigenvalues", static_cast<std::size_t>(i)), "expected eigenvalues in descending order");
  const double total = p.eigenvalues.sum();
  for (long q = 0; q < k; ++q) {
    const double expected = total > 0 ? p.eigenvalues(q) / total : 0.0;
    if (std::abs(contribution(q) - expected) > 1e-6)
      r.fail(Reader::index("pca.contribution", static_cast<std::size_t>(q)),
             "does not match the eigenvalues (expected " + std::to_string(expected) + ")");
  }
  p.weight_min = r.vector(r.field(pca, "weight_min", "pca"), "pca.weight_min", k);
  p.weight_max = r.vector(r.field(pca, "weight_max", "pca"), "pca.weight_max", k);
  if ((p.weight_min.array() > p.weight_max.array()).any()) r.fail("pca.weight_min", "expected weight_min <= weight_max");
  m.pca_subsample = static_cast<int>(r.integer(r.field(pca, "subsample", "pca"), "pca.subsample", 1, 1L << 30));
  p.training_frames = static_cast<int>(r.integer(r.field(pca, "training_frames", "pca"), "pca.training_frames", 0, 1L << 30));

  MappingTables& t = m.tables;
  t.components = static_cast<int>(k);
  const json& vis = r.field(j, "visemes", "");
  const std::string rule = r.text(r.field(vis, "rule", "visemes"), "visemes.rule");
  if (rule != "tertiles" && rule != "kmeans") r.fail("visemes.rule", "expected \"tertiles\" or \"kmeans\"");
  t.visemes.rule = parse_viseme_rule(rule);
  const Eigen::VectorXd thresholds = r.vector(r.field(vis, "thresholds", "visemes"), "visemes.thresholds", 2);
  if (thresholds(0) > thresholds(1)) r.fail("visemes.thresholds", "expected ascending thresholds");
  t.visemes.thresholds = {thresholds(0), thresholds(1)};
  const json& states = r.field(vis, "states", "visemes");
  if (!states.is_array()) r.fail("visemes.states", "expected an array");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string at = Reader::index("visemes.states", i);
    const PhoneState key{r.text(r.field(states[i], "phone", at), at + ".phone"),
                         static_cast<int>(r.integer(r.field(states[i], "state", at), at + ".state", 0, 1000))};
    if (t.visemes.pca1_mean.count(key)) r.fail(at, "the same (phone, state) appears twice");
    const double pca1 = r.number(r.field(states[i], "pca1", at), at + ".pca1");
    const int cls = static_cast<int>(r.integer(r.field(states[i], "class", at), at + ".class", 0, kVisemeClasses - 1));
    if (cls != t.visemes.classify(pca1))
      r.fail(at + ".class", "does not match the thresholds for pca1 " + std::to_string(pca1));
    t.visemes.pca1_mean[key] = pca1;
    t.visemes.of_state[key] = cls;
  }

  const json& mapping = r.field(j, "mapping", "");
  t.silence_phones = r.strings(r.field(mapping, "silence_phones", "mapping"), "mapping.silence_phones");
  const std::string silence = r.text(r.field(mapping, "silence", "mapping"), "mapping.silence");
  if (silence != "own-means" && silence != "closed-mouth")
    r.fail("mapping.silence", "expected \"own-means\" or \"closed-mouth\"");
  t.silence = parse_silence_policy(silence);
  t.min_count = static_cast<int>(r.integer(r.field(mapping, "min_count", "mapping"), "mapping.min_count", 1, 1L << 30));
  const long obs = 3 * k;
  t.v = read_table(r, mapping, "v", false, false, obs);
  t.sv = read_table(r, mapping, "sv", false, true, obs);
  t.psv = read_table(r, mapping, "psv", true, true, obs);
  t.fallback = read_stats(r, r.field(mapping, "fallback", "mapping"), "mapping.fallback", obs);
  if (mapping.contains("shrinkage")) {
    t.shrinkage = r.number(mapping.at("shrinkage"), "mapping.shrinkage");
    if (t.shrinkage < 0) r.fail("mapping.shrinkage", "expected a number >= 0 (frames)");
  }
  if (mapping.contains("method_shrinkage")) {
    const json& per = mapping.at("method_shrinkage");
    if (!per.is_object()) r.fail("mapping.method_shrinkage", "expected an object of method name: frames");
    for (const auto& [name, value] : per.items()) {
      const std::string at = "mapping.method_shrinkage." + name;
      bool shrunk = false;
      try {
        shrunk = uses_shrinkage(parse_method(name));
      } catch (const Error& e) {
        r.fail(at, e.what());
      }
      if (!shrunk) r.fail(at, "expected a *-map method (only they use shrinkage)");
      const double tau = r.number(value, at);
      if (tau < 0) r.fail(at, "expected a number >= 0 (frames)");
      t.method_shrinkage[name] = tau;
    }
  }
  if (j.contains("selection")) {
    const json& sel = j.at("selection");
    MethodSelection& s = m.selection;
    s.method = r.text(r.field(sel, "method", "selection"), "selection.method");
    try {
      parse_method(s.method);
    } catch (const Error& e) {
      r.fail("selection.method", e.what());
    }
    s.shrinkage = r.number(r.field(sel, "shrinkage", "selection"), "selection.shrinkage");
    s.ridge = r.number(r.field(sel, "ridge", "selection"), "selection.ridge");
    s.folds = static_cast<int>(r.integer(r.field(sel, "folds", "selection"), "selection.folds", 0, 1000000));
    s.error_mm = r.number(r.field(sel, "error_mm", "selection"), "selection.error_mm");
    s.closure_mm = r.number(r.field(sel, "closure_mm", "selection"), "selection.closure_mm");
    s.method_shrinkage = t.method_shrinkage;  // stored once, under mapping
    const json& rows = r.field(sel, "candidates", "selection");
    if (!rows.is_array()) r.fail("selection.candidates", "expected an array");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string at = Reader::index("selection.candidates", i);
      s.candidates.push_back({r.text(r.field(rows[i], "method", at), at + ".method"),
                              r.number(r.field(rows[i], "shrinkage", at), at + ".shrinkage"),
                              r.number(r.field(rows[i], "ridge", at), at + ".ridge"),
                              r.number(r.field(rows[i], "error_mm", at), at + ".error_mm"),
                              r.number(r.field(rows[i], "closure_mm", at), at + ".closure_mm")});
    }
  }
  if (j.contains("closure")) {
    const json& cj = j.at("closure");
    LipClosure& c = m.closure;
    c.phones = r.strings(r.field(cj, "phones", "closure"), "closure.phones");
    c.opening_mm = r.number(r.field(cj, "opening_mm", "closure"), "closure.opening_mm");
    c.taper_frames = static_cast<int>(r.integer(r.field(cj, "taper_frames", "closure"), "closure.taper_frames", 0, 1000));
    c.folds = static_cast<int>(r.integer(r.field(cj, "folds", "closure"), "closure.folds", 0, 1000000));
    const json& rows = r.field(cj, "candidates", "closure");
    if (!rows.is_array()) r.fail("closure.candidates", "expected an array");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string at = Reader::index("closure.candidates", i);
      c.candidates.push_back({static_cast<int>(r.integer(r.field(rows[i], "taper_frames", at), at + ".taper_frames", -1, 1000)),
                              r.number(r.field(rows[i], "error_mm", at), at + ".error_mm"),
                              r.number(r.field(rows[i], "closure_mm", at), at + ".closure_mm")});
    }
    if (!c.phones.empty() && !LipGap(m.pca).known())
      r.fail("closure.phones", "the face model has no lip_upper and lip_lower markers whose gap could close");
  }
  return m;
}

Method default_method(const FaceModelFile& model) {
  return model.selection.method.empty() ? kFallbackMethod : parse_method(model.selection.method);
}

std::string summarize(const FaceModelFile& model) {
  const PcaFaceBasis& p = model.pca;
  const MappingTables& t = model.tables;
  std::ostringstream out;
  out << std::fixed;
  out << "face model      " << kFaceFormat << " version " << kFaceFormatVersion << ", " << std::defaultfloat
      << model.frame_rate << std::fixed << " Hz parameter stream, units " << model.units << "\n";
  out << "markers         " << p.frame_size() / 3;
  if (!p.marker_names.empty()) {
    out << " (";
    for (std::size_t i = 0; i < p.marker_names.size(); ++i) out << (i ? " " : "") << p.marker_names[i];
    out << ")";
  }
  out << "\ntraining        " << model.training_utterances << " utterances, " << model.training_frames
      << " frames; PCA on every " << model.pca_subsample << "th (" << p.training_frames << " frames)\n";
  out << "components      " << p.num_components() << ", contribution";
  double cumulative = 0;
  for (double c : p.contribution) {
    cumulative += c;
    out << ' ' << std::setprecision(3) << c;
  }
  out << " (cumulative " << cumulative << ")\n";
  for (int q = 0; q < p.num_components(); ++q)
    out << "  PCA" << q + 1 << "          range [" << std::setprecision(2) << p.weight_min(q) << ", " << p.weight_max(q)
        << "]\n";
  std::array<int, kVisemeClasses> per_class{};
  for (const auto& [key, cls] : t.visemes.of_state) ++per_class[static_cast<std::size_t>(cls)];
  out << "visemes         " << to_string(t.visemes.rule) << ", PCA1 thresholds " << std::setprecision(3)
      << t.visemes.thresholds[0] << " " << t.visemes.thresholds[1] << "; (phone, state) per class " << per_class[0]
      << " / " << per_class[1] << " / " << per_class[2] << "\n";
  std::set<std::string> phones;
  for (const auto& [key, stats] : t.v) phones.insert(key.phone);
  out << "phones          " << phones.size() << " (silence: ";
  for (std::size_t i = 0; i < t.silence_phones.size(); ++i) out << (i ? " " : "") << t.silence_phones[i];
  out << ", " << to_string(t.silence) << ")\n";
  auto table_line = [&](const char* name, const std::map<ContextKey, ParameterStats>& table, int possible) {
    int usable = 0;
    for (const auto& [key, stats] : table) usable += stats.count >= t.min_count ? 1 : 0;
    int generation = 0;  // entries with MGE means (the *-mge methods)
    for (const auto& [key, stats] : table) generation += stats.generation_mean.size() ? 1 : 0;
    out << "  " << name << std::string(14 - std::char_traits<char>::length(name), ' ') << table.size()
        << " contexts seen (" << usable << " with >= " << t.min_count << " frames) of "
        << possible << " possible; " << generation << " with MGE means\n";
  };
  out << "tables          [static | delta | delta-delta] means and variances per context\n";
  const int states = static_cast<int>(t.v.size());
  table_line("HMM-V", t.v, states);
  table_line("HMM-SV", t.sv, states * kVisemeClasses);
  table_line("HMM-PSV", t.psv, states * kVisemeClasses * kVisemeClasses);
  if (t.shrinkage > 0) out << "shrinkage       " << std::setprecision(0) << t.shrinkage << " frames (the *-map methods)\n";
  for (const auto& [method, tau] : t.method_shrinkage)
    out << "  " << method << std::string(method.size() < 14 ? 14 - method.size() : 1, ' ') << std::setprecision(0) << tau
        << " frames (its cross-validated best)\n";
  const MethodSelection& s = model.selection;
  if (s.method.empty()) {
    out << "default method  " << to_string(kFallbackMethod) << " (no cross-validated selection in this model)\n";
  } else {
    out << "default method  " << s.method << ", chosen by " << s.folds << "-fold cross-validation over "
        << s.candidates.size() << " candidates: CV E " << std::setprecision(3) << s.error_mm << " mm";
    if (s.closure_mm >= 0) out << ", lip closure " << s.closure_mm << " mm";
    out << "\n";
  }
  const LipClosure& c = model.closure;
  if (!c.phones.empty()) {
    out << "lips close on  ";
    for (const std::string& phone : c.phones) out << " " << phone;
    out << " (to " << std::setprecision(2) << c.opening_mm << " mm, faded over " << c.taper_frames << " frames; "
        << c.folds << "-fold cross-validation)\n";
  } else if (!c.candidates.empty()) {
    out << "lips close on   nothing: cross-validation kept the tables' own lips\n";
  }
  return out.str();
}

void write_face_model(const std::filesystem::path& model_dir, const FaceModelFile& model) {
  write_file_atomic(model_dir / kFaceFileName, face_model_to_json(model));
}

FaceModelFile read_face_model(const std::filesystem::path& model_dir) {
  const std::filesystem::path path = model_dir / kFaceFileName;
  const std::string what = "the face model (is " + model_dir.string() + " a speechface model folder?)";
  return face_model_from_json(read_file(path, what), path.string());
}

}  // namespace speechface::face

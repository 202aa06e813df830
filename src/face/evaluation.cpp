#include "face/evaluation.h"

#include <cmath>
#include <iomanip>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.h"
#include "face/lip_closure.h"

namespace speechface::face {

double ErrorSum::mean() const {
  return count > 0 ? sum_mm / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

void ErrorSum::add(const ErrorSum& other) {
  sum_mm += other.sum_mm;
  count += other.count;
}

ErrorSum marker_error(const PcaFaceBasis& model, const Eigen::MatrixXd& recorded, const Eigen::MatrixXd& weights,
                      int max_length_mismatch) {
  if (recorded.cols() != model.frame_size())
    throw Error("evaluation: recorded markers have " + std::to_string(recorded.cols()) +
                " values per frame, the face model " + std::to_string(model.frame_size()));
  if (std::abs(recorded.rows() - weights.rows()) > max_length_mismatch)
    throw Error("evaluation: " + std::to_string(recorded.rows()) + " recorded frames but " +
                std::to_string(weights.rows()) + " synthesized (more than " + std::to_string(max_length_mismatch) +
                " apart: not the same utterance or not the same frame rate?)");
  const Eigen::Index n = std::min(recorded.rows(), weights.rows());
  const Eigen::MatrixXd synthesized = model.reconstruct_frames(weights.topRows(n));
  ErrorSum e;
  const Eigen::Index markers = recorded.cols() / 3;
  for (Eigen::Index t = 0; t < n; ++t)
    for (Eigen::Index m = 0; m < markers; ++m) {
      const double d = (recorded.block(t, 3 * m, 1, 3) - synthesized.block(t, 3 * m, 1, 3)).norm();
      if (!std::isfinite(d)) continue;  // a gap in the recording is not an error of ours
      e.sum_mm += d;
      ++e.count;
    }
  return e;
}

Eigen::MatrixXd synthesize_face(const PcaFaceBasis& model, const MappingTables& tables, const EvalUtterance& utterance,
                                Method method, const LipClosure* closure) {
  Eigen::MatrixXd weights = synthesize(tables, utterance.phone, utterance.state, method);
  if (closure) close_lips(*closure, LipGap(model), utterance.phone, weights);
  return weights;
}

std::map<std::string, double> evaluate_set(const PcaFaceBasis& model, const MappingTables& tables,
                                           const std::vector<EvalUtterance>& set, const std::vector<Method>& methods,
                                           const LipClosure* closure) {
  std::map<std::string, double> out;
  for (Method m : methods) {
    ErrorSum total;
    for (const EvalUtterance& u : set) {
      try {
        total.add(marker_error(model, u.markers, synthesize_face(model, tables, u, m, closure)));
      } catch (const Error& e) {
        throw Error("utterance '" + u.name + "': " + e.what());
      }
    }
    out[to_string(m)] = total.mean();
  }
  return out;
}

ErrorSum lip_closure_error(const PcaFaceBasis& model, const MappingTables& tables, const EvalUtterance& u,
                           const Eigen::MatrixXd& weights, const LipClosureOptions& options) {
  ErrorSum out;
  const LipGap lips(model);  // which markers are the lips
  if (!lips.known()) return out;
  const Eigen::Index upper = lips.upper, lower = lips.lower;
  auto gap = [&](const auto& frame) { return (frame.segment(3 * upper, 3) - frame.segment(3 * lower, 3)).norm(); };
  const double base_gap = gap(model.base);
  const Eigen::MatrixXd synthesized = model.reconstruct_frames(weights);
  const Eigen::Index n = std::min({synthesized.rows(), u.markers.rows(), static_cast<Eigen::Index>(u.phone.size())});
  for (Eigen::Index t = 0; t < n; ++t) {
    if (tables.is_silence(u.phone[static_cast<std::size_t>(t)])) continue;
    const double recorded = gap(u.markers.row(t).transpose());
    if (!std::isfinite(recorded) || recorded > base_gap + options.shut_margin_mm) continue;
    out.sum_mm += std::abs(gap(synthesized.row(t).transpose()) - recorded);
    ++out.count;
  }
  return out;
}

std::map<std::string, double> evaluate_lip_closure(const PcaFaceBasis& model, const MappingTables& tables,
                                                   const std::vector<EvalUtterance>& set,
                                                   const std::vector<Method>& methods, const LipClosureOptions& options,
                                                   const LipClosure* closure) {
  if (!LipGap(model).known()) return {};
  std::map<std::string, double> out;
  for (Method m : methods) {
    ErrorSum total;
    for (const EvalUtterance& u : set) total.add(lip_closure_error(model, tables, u, synthesize_face(model, tables, u, m, closure), options));
    out[to_string(m)] = total.mean();  // NaN when no frame was shut
  }
  return out;
}

nlohmann::json TableResult::to_json() const {
  nlohmann::json j;
  auto put = [&](const char* key, const std::map<std::string, double>& m) {
    if (m.empty()) return;
    j[key] = nlohmann::json::object();
    for (const auto& [name, mm] : m) j[key][name] = mm;
  };
  put("closed", closed);
  put("open", open);
  put("closed_forced", closed_forced);
  put("open_forced", open_forced);
  if (!closure_closed.empty() || !closure_open.empty()) {
    nlohmann::json c = nlohmann::json::object();
    for (const auto& [name, mm] : closure_closed) c["closed"][name] = mm;
    for (const auto& [name, mm] : closure_open) c["open"][name] = mm;
    j["lip_closure"] = c;
  }
  j["components"] = components;
  j["contribution"] = contribution;
  if (phone_accuracy >= 0) j["phone_accuracy"] = phone_accuracy;
  if (!default_method.empty()) j["default_method"] = default_method;
  if (!selection.method.empty())
    j["cross_validation"] = {{"method", selection.method},       {"folds", selection.folds},
                             {"error_mm", selection.error_mm},   {"closure_mm", selection.closure_mm},
                             {"shrinkage", selection.shrinkage}, {"ridge", selection.ridge},
                             {"method_shrinkage", selection.method_shrinkage}};
  return j;
}

std::string TableResult::to_markdown() const {
  // Built with ostream inserts: GCC 12 warns falsely (-Wrestrict) on `"literal" + std::string`.
  std::set<std::string> names;
  for (const auto* m : {&closed, &open, &closed_forced, &open_forced})
    for (const auto& [name, mm] : *m) names.insert(name);
  std::ostringstream md;
  md << std::fixed;
  auto cell = [&](const std::map<std::string, double>& m, const std::string& name) {
    const auto it = m.find(name);
    if (it == m.end() || !std::isfinite(it->second))
      md << " - |";
    else
      md << ' ' << std::setprecision(2) << it->second << " |";
  };
  const bool closure = !closure_closed.empty() || !closure_open.empty();
  md << "| method | closed E (mm) | open E (mm) | closed, forced (mm) | open, forced (mm) |"
     << (closure ? " lip gap at closures, closed (mm) | open (mm) |" : "") << "\n"
     << "| --- | --- | --- | --- | --- |" << (closure ? " --- | --- |" : "") << "\n";
  for (const std::string& name : names) {
    md << "| " << name << " |";
    for (const auto* m : {&closed, &open, &closed_forced, &open_forced}) cell(*m, name);
    if (closure)
      for (const auto* m : {&closure_closed, &closure_open}) cell(*m, name);
    md << '\n';
  }
  md << '\n' << components << " components, contribution" << std::setprecision(3);
  double cumulative = 0;
  for (double c : contribution) {
    cumulative += c;
    md << ' ' << c;
  }
  md << " (cumulative " << cumulative << ")";
  if (phone_accuracy >= 0) md << "; phone accuracy " << std::setprecision(1) << phone_accuracy << " %";
  md << '\n';
  return md.str();
}

}  // namespace speechface::face

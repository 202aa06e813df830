#include "markers/marker_file.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/file.h"
#include "core/text_fields.h"
#include "markers/c3d.h"
#include "markers/head_motion.h"
#include "markers/markers.h"

namespace speechface::markers {
namespace fs = std::filesystem;

namespace {
bool is_c3d(const fs::path& file) { return lower_extension(file) == ".c3d"; }
}  // namespace

MarkerFileInfo describe_marker_file(const fs::path& file) {
  MarkerFileInfo result;
  MarkerData data;
  nlohmann::ordered_json c3d_facts;
  if (is_c3d(file)) {
    // Describe a truncated C3D instead of refusing it: say what it declares and holds.
    const C3dInfo c3d = read_c3d_info(file);
    data = read_c3d(file, {.keep_complete_frames = true});
    c3d_facts["processor"] = c3d_processor_name(c3d.processor);
    c3d_facts["storage"] = c3d.float_storage ? "float" : "integer";
    c3d_facts["declared_frames"] = c3d.declared_frames;
    c3d_facts["analog_values_per_frame"] = c3d.analog_values_per_frame;
    result.held_frames = c3d.complete_frames_in_file;
    result.declared_frames = c3d.declared_frames;
  } else {
    data = read_markers(file);
  }
  long gaps = 0;
  for (const Eigen::Vector3d& p : data.positions) gaps += p.hasNaN();
  nlohmann::ordered_json& info = result.info;
  info["markers"] = data.marker_count();
  info["rate"] = data.rate;
  info["frames"] = data.frames;
  info["first_frame"] = data.first_frame;
  info["units"] = data.units;
  info["duration"] = data.duration();
  info["gaps"] = gaps;
  info["labels"] = data.labels;
  for (const auto& [key, value] : c3d_facts.items()) info[key] = value;
  result.labels = std::move(data.labels);
  return result;
}

std::string MarkerFileInfo::to_text() const {
  const auto json = [](const nlohmann::ordered_json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); };
  std::string out;
  for (const auto& [key, value] : info.items())
    if (key != "labels") out += key + ": " + (value.is_string() ? value.get<std::string>() : json(value)) + "\n";
  return out + "labels: " + text::join(labels, " ") + "\n";
}

std::string MarkerFileInfo::to_json_text() const {
  return info.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::optional<GapReport> convert_marker_file(const fs::path& in, const fs::path& out, const ConvertOptions& options) {
  MarkerData data = read_markers(in);
  std::optional<GapReport> report;
  if (options.fill_gaps_seconds > 0) {
    const int max_gap = std::max(1, static_cast<int>(std::lround(options.fill_gaps_seconds * data.rate)));
    report = fill_gaps(data, max_gap);
  }
  if (!options.head_markers.empty()) remove_head_motion(data, options.head_markers);
  if (out.extension() == ".trc") write_trc(out, data);
  else if (is_c3d(out)) write_c3d(out, data);
  else throw Error(out.string() + ": expected an output name ending in .trc or .c3d");
  return report;
}

}  // namespace speechface::markers

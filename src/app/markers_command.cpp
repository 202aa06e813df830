// `speechface markers info FILE`: what a marker file holds (TRC, C3D, CSV).
// `speechface markers convert IN OUT`: between the formats, optionally gap-filled and
// head-stabilised.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "core/file.h"
#include "markers/c3d.h"
#include "markers/gaps.h"
#include "markers/head_motion.h"
#include "markers/markers.h"

namespace speechface::app {

namespace {

bool is_c3d(const std::filesystem::path& file) { return lower_extension(file) == ".c3d"; }

struct MarkersInfoOptions {
  std::filesystem::path file;
  std::string format = "text";
};

void print_info(const MarkersInfoOptions& opts) {
  markers::MarkerData data;
  nlohmann::ordered_json c3d_facts;
  if (is_c3d(opts.file)) {
    // Describe a truncated C3D instead of refusing it: say what it declares and holds.
    const markers::C3dInfo c3d = markers::read_c3d_info(opts.file);
    data = markers::read_c3d(opts.file, {.keep_complete_frames = true});
    c3d_facts["processor"] = markers::c3d_processor_name(c3d.processor);
    c3d_facts["storage"] = c3d.float_storage ? "float" : "integer";
    c3d_facts["declared_frames"] = c3d.declared_frames;
    c3d_facts["analog_values_per_frame"] = c3d.analog_values_per_frame;
    if (c3d.complete_frames_in_file < c3d.declared_frames)
      std::fprintf(stderr, "speechface: warning: %s: truncated: holds %d of the %d frames it declares\n",
                   opts.file.c_str(), c3d.complete_frames_in_file, c3d.declared_frames);
  } else {
    data = markers::read_markers(opts.file);
  }
  long gaps = 0;
  for (const Eigen::Vector3d& p : data.positions) gaps += p.hasNaN();
  nlohmann::ordered_json info;  // in the documented order: markers, rate, frames, ...
  info["markers"] = data.marker_count();
  info["rate"] = data.rate;
  info["frames"] = data.frames;
  info["first_frame"] = data.first_frame;
  info["units"] = data.units;
  info["duration"] = data.duration();
  info["gaps"] = gaps;
  info["labels"] = data.labels;
  for (const auto& [key, value] : c3d_facts.items()) info[key] = value;
  if (opts.format == "json") {
    // Labels from other vendors may hold bytes that are not UTF-8: shown as U+FFFD, not a crash.
    std::printf("%s\n", info.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return;
  }
  std::printf("file: %s\n", opts.file.c_str());
  for (const auto& [key, value] : info.items()) {
    if (key == "labels") continue;
    std::printf("%s: %s\n", key.c_str(), value.is_string() ? value.get<std::string>().c_str() : value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  std::string labels;
  for (const std::string& l : data.labels) labels += (labels.empty() ? "" : " ") + l;
  std::printf("labels: %s\n", labels.c_str());
}

struct MarkersConvertOptions {
  std::filesystem::path in, out;
  double fill_gaps_seconds = 0;
  std::vector<std::string> head_markers;
};

void convert(const MarkersConvertOptions& opts) {
  markers::MarkerData data = markers::read_markers(opts.in);
  if (opts.fill_gaps_seconds > 0) {
    const int max_gap = std::max(1, static_cast<int>(std::lround(opts.fill_gaps_seconds * data.rate)));
    const markers::GapReport report = markers::fill_gaps(data, max_gap);
    std::fprintf(stderr, "speechface: filled %d gaps (%d frames); %zu longer gaps left\n", report.filled_gaps,
                 report.filled_frames, report.unfilled.size());
  }
  if (!opts.head_markers.empty()) markers::remove_head_motion(data, opts.head_markers);
  const std::string ext = opts.out.extension().string();
  if (ext == ".trc") markers::write_trc(opts.out, data);
  else if (is_c3d(opts.out)) markers::write_c3d(opts.out, data);
  else throw Error(opts.out.string() + ": expected an output name ending in .trc or .c3d");
  std::printf("%s\n", opts.out.c_str());
}

}  // namespace

void add_markers_command(CLI::App& root) {
  CLI::App* markers = root.add_subcommand("markers", "Inspect 3-D marker files (TRC, C3D, CSV)");
  markers->require_subcommand(1);
  auto opts = std::make_shared<MarkersInfoOptions>();
  CLI::App* info = markers->add_subcommand("info", "Print the markers, rate, frames and units of a marker file");
  info->add_option("file", opts->file, "Marker file (.trc, .c3d, .csv)")->required()->check(CLI::ExistingFile);
  info->add_option("--format", opts->format, "Output format")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  info->callback([opts] { print_info(*opts); });

  auto conv = std::make_shared<MarkersConvertOptions>();
  CLI::App* convert_cmd = markers->add_subcommand("convert", "Convert a marker file to TRC or C3D (by OUT's extension)");
  convert_cmd->add_option("in", conv->in, "Marker file (.trc, .c3d, .csv)")->required()->check(CLI::ExistingFile);
  convert_cmd->add_option("out", conv->out, "Output file (.trc or .c3d, float, Intel)")->required();
  convert_cmd->add_option("--fill-gaps", conv->fill_gaps_seconds, "Interpolate gaps up to this many seconds")
      ->check(CLI::PositiveNumber);
  convert_cmd->add_option("--stabilise", conv->head_markers, "Remove the rigid motion of these head markers (3 or more)")
      ->delimiter(',');
  convert_cmd->callback([conv] { convert(*conv); });
}

}  // namespace speechface::app

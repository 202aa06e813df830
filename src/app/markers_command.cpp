// `speechface markers info FILE`: what a marker file holds (TRC, C3D, CSV).
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "corpus/c3d.h"
#include "corpus/markers.h"

namespace speechface::app {

namespace {

struct MarkersInfoOptions {
  std::filesystem::path file;
  std::string format = "text";
};

void print_info(const MarkersInfoOptions& opts) {
  corpus::MarkerData data;
  nlohmann::ordered_json c3d_facts;
  if (opts.file.extension() == ".c3d" || opts.file.extension() == ".C3D") {
    // Describe a truncated C3D instead of refusing it: say what it declares and holds.
    const corpus::C3dInfo c3d = corpus::read_c3d_info(opts.file);
    data = corpus::read_c3d(opts.file, {.keep_complete_frames = true});
    c3d_facts["processor"] = corpus::c3d_processor_name(c3d.processor);
    c3d_facts["storage"] = c3d.float_storage ? "float" : "integer";
    c3d_facts["declared_frames"] = c3d.declared_frames;
    c3d_facts["analog_values_per_frame"] = c3d.analog_values_per_frame;
    if (c3d.complete_frames_in_file < c3d.declared_frames)
      std::fprintf(stderr, "speechface: warning: %s: truncated: holds %d of the %d frames it declares\n",
                   opts.file.c_str(), c3d.complete_frames_in_file, c3d.declared_frames);
  } else {
    data = corpus::read_markers(opts.file);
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
    std::printf("%s\n", info.dump(2).c_str());
    return;
  }
  std::printf("file: %s\n", opts.file.c_str());
  for (const auto& [key, value] : info.items()) {
    if (key == "labels") continue;
    std::printf("%s: %s\n", key.c_str(), value.is_string() ? value.get<std::string>().c_str() : value.dump().c_str());
  }
  std::string labels;
  for (const std::string& l : data.labels) labels += (labels.empty() ? "" : " ") + l;
  std::printf("labels: %s\n", labels.c_str());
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
}

}  // namespace speechface::app

// `speechface markers info FILE`: what a marker file holds (TRC, C3D, CSV).
// `speechface markers convert IN OUT`: between the formats, optionally gap-filled and
// head-stabilised. Option parsing and printing around markers/marker_file.h.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "markers/marker_file.h"

namespace speechface::app {

void add_markers_command(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("markers", "Inspect 3-D marker files (TRC, C3D, CSV)");
  cmd->require_subcommand(1);
  struct InfoArgs {
    std::filesystem::path file;
    std::string format = "text";
  };
  auto opts = std::make_shared<InfoArgs>();
  CLI::App* info = cmd->add_subcommand("info", "Print the markers, rate, frames and units of a marker file");
  info->add_option("file", opts->file, "Marker file (.trc, .c3d, .csv)")->required()->check(CLI::ExistingFile);
  info->add_option("--format", opts->format, "Output format")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  info->callback([opts] {
    const markers::MarkerFileInfo m = markers::describe_marker_file(opts->file);
    if (m.truncated())
      std::fprintf(stderr, "speechface: warning: %s: truncated: holds %d of the %d frames it declares\n",
                   opts->file.c_str(), m.held_frames, m.declared_frames);
    if (opts->format == "json")
      std::printf("%s\n", m.to_json_text().c_str());
    else
      std::printf("file: %s\n%s", opts->file.c_str(), m.to_text().c_str());
  });

  struct ConvertArgs {
    std::filesystem::path in, out;
    markers::ConvertOptions convert;
  };
  auto conv = std::make_shared<ConvertArgs>();
  CLI::App* convert_cmd = cmd->add_subcommand("convert", "Convert a marker file to TRC or C3D (by OUT's extension)");
  convert_cmd->add_option("in", conv->in, "Marker file (.trc, .c3d, .csv)")->required()->check(CLI::ExistingFile);
  convert_cmd->add_option("out", conv->out, "Output file (.trc or .c3d, float, Intel)")->required();
  convert_cmd->add_option("--fill-gaps", conv->convert.fill_gaps_seconds, "Interpolate gaps up to this many seconds")
      ->check(CLI::PositiveNumber);
  convert_cmd->add_option("--stabilise", conv->convert.head_markers, "Remove the rigid motion of these head markers (3 or more)")
      ->delimiter(',');
  convert_cmd->callback([conv] {
    if (const auto report = markers::convert_marker_file(conv->in, conv->out, conv->convert))
      std::fprintf(stderr, "speechface: filled %d gaps (%d frames); %zu longer gaps left\n", report->filled_gaps,
                   report->filled_frames, report->unfilled.size());
    std::printf("%s\n", conv->out.c_str());
  });
}

}  // namespace speechface::app

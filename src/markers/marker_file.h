// A marker file as a whole: what it holds (`markers info`) and the same markers in another
// format, gap-filled and head-stabilised on the way (`markers convert`).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "markers/gaps.h"

namespace speechface::markers {

struct MarkerFileInfo {
  // In the documented order: markers, rate, frames, first_frame, units, duration, gaps (NaN
  // positions), labels; then, for a C3D, processor, storage, declared_frames and
  // analog_values_per_frame. Labels are the file's bytes, which need not be UTF-8.
  nlohmann::ordered_json info;
  std::vector<std::string> labels;
  // A truncated C3D is described, not refused: the complete frames it holds of those it declares.
  int held_frames = 0, declared_frames = 0;
  bool truncated() const { return held_frames < declared_frames; }
  // `markers info`: "key: value" lines in `info`'s order, then "labels: " and the labels
  // space-separated, each line ending in a newline; or `info` as JSON indented by 2. Bytes
  // that are not UTF-8 stay as they are in a text value and show as U+FFFD in JSON.
  std::string to_text() const;
  std::string to_json_text() const;
};
// TRC, C3D or CSV by extension (read_markers). Throws Error naming the file.
MarkerFileInfo describe_marker_file(const std::filesystem::path& file);

struct ConvertOptions {
  double fill_gaps_seconds = 0;           // > 0: gaps up to this long interpolated (fill_gaps)
  std::vector<std::string> head_markers;  // 3 or more: their rigid motion removed (remove_head_motion)
};
// IN (TRC, C3D, CSV) written as OUT, a .trc or a .c3d (float, Intel) by OUT's extension;
// another extension is an Error. Returns the gap filling's report when it ran.
std::optional<GapReport> convert_marker_file(const std::filesystem::path& in, const std::filesystem::path& out,
                                             const ConvertOptions& options = {});

}  // namespace speechface::markers

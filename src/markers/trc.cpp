// TRC: the tab-separated marker format of Motion Analysis and OpenSim
// (layout in docs/marker-formats.md).
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/file.h"
#include "core/error.h"
#include "markers/markers.h"
#include "core/text_fields.h"

namespace speechface::markers {

namespace {

struct Line {
  std::string_view text;
  int number = 0;  // 1-based
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  int number = 1;
  for (std::string_view rest = text; !rest.empty(); ++number) {
    const size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, number});
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return lines;
}

int column_of(std::string_view line, std::string_view field) {
  return static_cast<int>(field.data() - line.data()) + 1;
}

[[noreturn]] void fail_at(const std::filesystem::path& path, const Line& line, std::string_view field,
                          const std::string& message) {
  throw Error(FileLoc{path.string(), line.number, column_of(line.text, field)}, message);
}

[[noreturn]] void fail_at(const std::filesystem::path& path, int line, const std::string& message) {
  throw Error(FileLoc{path.string(), line}, message);
}

}  // namespace

MarkerData read_trc(const std::filesystem::path& path) {
  const std::string text = read_file(path, "the TRC file");
  const std::vector<Line> lines = split_lines(text::strip_bom(text));
  if (lines.size() < 5)
    fail_at(path, static_cast<int>(lines.size()) + 1,
            "truncated TRC header: expected 5 header lines (PathFileType, keys, values, "
            "marker names, X1 Y1 Z1 ...)");
  if (text::trim(lines[0].text).rfind("PathFileType", 0) != 0)
    fail_at(path, 1, "expected a TRC file starting with 'PathFileType'");

  // Lines 2 and 3: keys and their values, matched by column.
  const auto keys = text::split_fields(lines[1].text, '\t');
  const auto values = text::split_fields(lines[2].text, '\t');
  std::map<std::string, std::string_view, std::less<>> header;
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string_view key = text::trim(keys[i]);
    if (key.empty()) continue;
    if (i >= values.size()) fail_at(path, 3, "no value for header key '" + std::string(key) + "' (line 2)");
    header.emplace(std::string(key), values[i]);
  }
  const auto number = [&](std::string_view key) -> double {
    const auto it = header.find(key);
    if (it == header.end()) fail_at(path, 2, "missing header key '" + std::string(key) + "'");
    const auto v = text::parse_double(it->second);
    if (!v) fail_at(path, lines[2], it->second, "expected a number for " + std::string(key));
    return *v;
  };

  MarkerData data;
  data.rate = number("DataRate");
  if (!(data.rate > 0)) fail_at(path, 3, "DataRate must be positive");
  const double frames_declared = number("NumFrames");
  const double markers_declared = number("NumMarkers");
  if (frames_declared < 0 || markers_declared < 0 || frames_declared != std::floor(frames_declared) ||
      markers_declared != std::floor(markers_declared))
    fail_at(path, 3, "NumFrames and NumMarkers must be non-negative whole numbers");
  const auto units = header.find("Units");
  if (units == header.end()) fail_at(path, 2, "missing header key 'Units'");
  data.units = std::string(text::trim(units->second));
  if (millimetres_per_unit(data.units) == 0)
    fail_at(path, lines[2], units->second, "unknown Units '" + data.units + "': expected mm, cm or m");

  // Line 4: "Frame#  Time  NAME  <empty> <empty>  NAME ...".
  const auto names = text::split_fields(lines[3].text, '\t');
  for (size_t i = 2; i < names.size(); ++i) {
    const std::string_view name = text::trim(names[i]);
    if (!name.empty()) data.labels.emplace_back(name);
  }
  if (static_cast<double>(data.labels.size()) != markers_declared)
    fail_at(path, 4,
            "NumMarkers is " + text::format_exact(markers_declared) + " but line 4 names " +
                std::to_string(data.labels.size()) + " markers");
  const size_t n_markers = data.labels.size();

  // Line 5 names the coordinate columns; the data rows follow after optional blank lines.
  std::vector<Eigen::Vector3d> positions;
  // At most one frame per line of the file: a header claiming 1e115 frames reserves nothing
  // absurd (and is refused below when the rows do not match).
  positions.reserve(static_cast<size_t>(std::min(frames_declared, static_cast<double>(lines.size()))) * n_markers);
  long previous_frame = 0;
  int rows = 0;
  for (size_t li = 5; li < lines.size(); ++li) {
    const Line& line = lines[li];
    if (text::trim(line.text).empty()) continue;
    const auto fields = text::split_fields(line.text, '\t');
    const auto frame = text::parse_long(fields[0]);
    if (!frame) fail_at(path, line, fields[0], "expected a frame number");
    if (rows == 0) {
      if (*frame < 0 || *frame > kMaxFirstFrame)
        fail_at(path, line, fields[0], "expected a frame number in 0.." + std::to_string(kMaxFirstFrame));
      data.first_frame = static_cast<int>(*frame);
    } else if (*frame != previous_frame + 1) {
      fail_at(path, line, fields[0],
              "expected frame " + std::to_string(previous_frame + 1) + " (frames must be consecutive)");
    }
    previous_frame = *frame;
    if (fields.size() < 2 || !text::parse_double(fields[1]))
      fail_at(path, line, fields.size() < 2 ? fields[0] : fields[1], "expected the time after the frame number");
    if (fields.size() > 2 + 3 * n_markers) {
      // Trailing empty fields are harmless (some writers end every row with a tab).
      for (size_t i = 2 + 3 * n_markers; i < fields.size(); ++i)
        if (!text::trim(fields[i]).empty())
          fail_at(path, line, fields[i],
                  "expected " + std::to_string(2 + 3 * n_markers) + " fields (frame, time, x y z per marker)");
    }
    for (size_t m = 0; m < n_markers; ++m) {
      Eigen::Vector3d p;
      bool gap = false;
      for (size_t axis = 0; axis < 3; ++axis) {
        const size_t col = 2 + 3 * m + axis;
        // Missing trailing fields are gaps: writers leave the row short after the last
        // marker they saw.
        const std::string_view field = col < fields.size() ? fields[col] : std::string_view{};
        if (text::trim(field).empty()) {
          gap = true;
          continue;
        }
        const auto v = text::parse_double(field);
        if (!v) fail_at(path, line, field, "expected a coordinate of marker '" + data.labels[m] + "' or an empty field");
        if (std::isinf(*v))
          fail_at(path, line, field, "infinite coordinate of marker '" + data.labels[m] + "' (a gap is an empty field)");
        p[static_cast<Eigen::Index>(axis)] = *v;
        if (std::isnan(*v)) gap = true;
      }
      positions.push_back(gap ? gap_position() : p);
    }
    ++rows;
  }
  if (static_cast<double>(rows) != frames_declared)
    fail_at(path, lines.back().number,
            "NumFrames is " + text::format_exact(frames_declared) + " but " + std::to_string(rows) +
                " frame rows follow" + (rows < frames_declared ? " (truncated file?)" : ""));
  data.frames = rows;
  data.positions = std::move(positions);
  convert_to_millimetres(data, path.string());
  return data;
}

void write_trc(const std::filesystem::path& path, const MarkerData& data) {
  if (!(data.rate > 0)) fail_in_file(path, "cannot write TRC: the marker rate must be positive");
  if (data.positions.size() != static_cast<size_t>(data.frames) * data.labels.size())
    fail_in_file(path, "cannot write TRC: positions do not hold frames x markers entries");
  for (const std::string& label : data.labels)
    if (label.empty() || label.find_first_of("\t\r\n") != std::string::npos)
      fail_in_file(path, "cannot write TRC: marker names must be non-empty and free of tabs and newlines");

  using text::format_exact;
  const std::string rate = format_exact(data.rate);
  const std::string frames = std::to_string(data.frames);
  std::string out;
  out += "PathFileType\t4\t(X/Y/Z)\t" + path.filename().string() + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + frames + "\t" + std::to_string(data.labels.size()) + "\t" + data.units + "\t" +
         rate + "\t" + std::to_string(data.first_frame) + "\t" + frames + "\n";
  out += "Frame#\tTime";
  for (const std::string& label : data.labels) out += "\t" + label + "\t\t";
  out += "\n\t";
  for (size_t m = 1; m <= data.labels.size(); ++m) {
    const std::string n = std::to_string(m);
    out += "\tX" + n + "\tY" + n + "\tZ" + n;
  }
  out += "\n\n";
  for (int f = 0; f < data.frames; ++f) {
    out += std::to_string(data.first_frame + f);
    out += '\t';
    out += format_exact((data.first_frame - 1 + f) / data.rate);
    for (int m = 0; m < data.marker_count(); ++m) {
      const Eigen::Vector3d& p = data.at(f, m);
      for (int axis = 0; axis < 3; ++axis) {
        out += '\t';
        if (!p.hasNaN()) out += format_exact(p[axis]);
      }
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

}  // namespace speechface::markers

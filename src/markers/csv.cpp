// CSV markers: "time,NAME_x,NAME_y,NAME_z,..." in millimetres, one row per frame
// (docs/marker-formats.md). The rate comes from the time column.
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/file.h"
#include "markers/markers.h"
#include "core/text_fields.h"

namespace speechface::markers {

MarkerData read_csv(const std::filesystem::path& path) {
  std::istringstream in(read_file(path, "the marker CSV file"));
  const auto fail = [&](int line, int column, const std::string& message) -> void {
    throw Error(FileLoc{path.string(), line, column}, message);
  };

  std::string line;
  int line_number = 0;
  MarkerData data;
  // Header.
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1) line = std::string(text::strip_bom(line));
    if (!text::trim(line).empty()) break;
  }
  if (text::trim(line).empty()) fail(line_number, 0, "empty file: expected the header 'time,NAME_x,NAME_y,NAME_z,...'");
  const auto header = text::split_fields(text::trim(line), ',');
  if (text::trim(header[0]) != "time")
    fail(line_number, 1, "expected the first column to be 'time'");
  if ((header.size() - 1) % 3 != 0)
    fail(line_number, 0, "expected 1 + 3 x markers columns (time, then NAME_x,NAME_y,NAME_z per marker)");
  for (size_t c = 1; c < header.size(); c += 3) {
    static constexpr const char* kAxes[] = {"_x", "_y", "_z"};
    std::string name;
    for (size_t axis = 0; axis < 3; ++axis) {
      const std::string_view col = text::trim(header[c + axis]);
      const int column = static_cast<int>(header[c + axis].data() - text::trim(line).data()) + 1;
      if (col.size() < 3 || col.substr(col.size() - 2) != kAxes[axis])
        fail(line_number, column,
             "expected a column named NAME" + std::string(kAxes[axis]) + ", found '" + std::string(col) + "'");
      const std::string_view stem = col.substr(0, col.size() - 2);
      if (axis == 0) name = std::string(stem);
      else if (stem != name)
        fail(line_number, column, "expected " + name + kAxes[axis] + " after " + name + "_x");
    }
    data.labels.push_back(name);
  }

  std::vector<double> times;
  std::vector<int> time_lines;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view row = text::trim(line);
    if (row.empty()) continue;
    const auto fields = text::split_fields(row, ',');
    const auto column = [&](size_t i) { return static_cast<int>(fields[i].data() - row.data()) + 1; };
    if (fields.size() != header.size())
      fail(line_number, 0,
           "expected " + std::to_string(header.size()) + " fields like the header, found " +
               std::to_string(fields.size()));
    const auto t = text::parse_double(fields[0]);
    if (!t || !std::isfinite(*t)) fail(line_number, 1, "expected the time in seconds");
    times.push_back(*t);
    time_lines.push_back(line_number);
    for (size_t m = 0; m < data.labels.size(); ++m) {
      Eigen::Vector3d p;
      bool gap = false;
      for (size_t axis = 0; axis < 3; ++axis) {
        const size_t i = 1 + 3 * m + axis;
        if (text::trim(fields[i]).empty()) {
          gap = true;
          continue;
        }
        const auto v = text::parse_double(fields[i]);
        if (!v) fail(line_number, column(i), "expected a coordinate of marker '" + data.labels[m] + "', NaN or an empty field");
        if (std::isinf(*v))
          fail(line_number, column(i), "infinite coordinate of marker '" + data.labels[m] + "' (a gap is NaN or an empty field)");
        p[static_cast<Eigen::Index>(axis)] = *v;
        if (std::isnan(*v)) gap = true;
      }
      data.positions.push_back(gap ? gap_position() : p);
    }
  }
  if (times.size() < 2) fail(line_number, 0, "expected at least two frames: the rate comes from the time column");

  // Uniform sampling: every step within 1 % of the first (recorders round times); the
  // rate then comes from the whole span, which rounding disturbs least.
  const double step = times[1] - times[0];
  if (!(step > 0)) fail(time_lines[1], 1, "expected increasing times");
  for (size_t i = 1; i < times.size(); ++i)
    if (std::abs(times[i] - times[i - 1] - step) > 0.01 * step)
      fail(time_lines[i], 1,
           "expected uniformly spaced times (step " + text::format_exact(step) + " s), found a step of " +
               text::format_exact(times[i] - times[i - 1]) + " s");
  data.rate = static_cast<double>(times.size() - 1) / (times.back() - times.front());
  // Round a rate read from rounded times (99.9999 Hz) to the whole number it stands for.
  if (std::abs(data.rate - std::round(data.rate)) < 1e-3 * data.rate) data.rate = std::round(data.rate);
  data.frames = static_cast<int>(times.size());
  const double first_frame = std::round(times.front() * data.rate) + 1;
  if (!(first_frame >= 0 && first_frame <= kMaxFirstFrame))
    fail(time_lines[0], 1, "the first time makes frame " + text::format_exact(first_frame) + ", outside 0.." +
                               std::to_string(kMaxFirstFrame));
  data.first_frame = static_cast<int>(first_frame);
  data.units = "mm";
  return data;
}

}  // namespace speechface::markers

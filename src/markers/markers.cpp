#include "markers/markers.h"

#include <algorithm>
#include <cctype>
#include <limits>

#include "markers/c3d.h"
#include "core/text_fields.h"
#include "core/error.h"

namespace speechface::markers {

int MarkerData::marker_index(std::string_view name) const {
  const auto it = std::find(labels.begin(), labels.end(), name);
  return it == labels.end() ? -1 : static_cast<int>(it - labels.begin());
}

void MarkerData::resize(int frame_count) {
  frames = frame_count;
  positions.assign(static_cast<size_t>(frame_count) * labels.size(), gap_position());
}

Eigen::Vector3d gap_position() {
  return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
}  // namespace

MarkerData read_markers(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".trc") return read_trc(path);
  if (ext == ".c3d") return read_c3d(path);
  if (ext == ".csv") return read_csv(path);
  fail_in_file(path, "unknown marker file type '" + path.extension().string() +
                         "': expected .trc, .c3d or .csv");
}

double millimetres_per_unit(std::string_view units) {
  const std::string u = lower(text::trim(units));
  if (u == "mm") return 1.0;
  if (u == "cm") return 10.0;
  if (u == "m") return 1000.0;
  return 0.0;
}

void convert_to_millimetres(MarkerData& data, const std::string& where) {
  const double scale = millimetres_per_unit(data.units);
  if (scale == 0.0)
    throw Error(where + ": unknown marker units '" + data.units + "': expected mm, cm or m");
  if (scale != 1.0)
    for (Eigen::Vector3d& p : data.positions) p *= scale;
  data.units = "mm";
}

}  // namespace speechface::markers

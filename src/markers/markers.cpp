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

// What no capture system writes, whatever the format allows: refused with the reason, so a
// damaged or hostile file never reaches resampling (a rate of 1e30 Hz) or training (an
// infinite coordinate). NaN stays a gap, as every format defines it.
void check_plausible(const MarkerData& data, const std::filesystem::path& path) {
  if (!(data.rate > 0.0 && data.rate <= kMaxMarkerRate))
    fail_in_file(path, "a marker rate of " + std::to_string(data.rate) + " Hz is not plausible (expected 0 < rate <= " +
                           std::to_string(static_cast<int>(kMaxMarkerRate)) + " Hz)");
  if (data.first_frame < 0 || data.first_frame > kMaxFirstFrame)
    fail_in_file(path, "first frame " + std::to_string(data.first_frame) + " is outside 0.." +
                           std::to_string(kMaxFirstFrame));
  for (size_t i = 0; i < data.positions.size(); ++i)
    if (data.positions[i].array().isInf().any())
      fail_in_file(path, "marker " + data.labels[i % data.labels.size()] + " in frame " +
                             std::to_string(data.first_frame + static_cast<long>(i / data.labels.size())) +
                             " has an infinite coordinate (a gap is written as an empty field or NaN)");
}

}  // namespace

MarkerData read_markers(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  MarkerData data;
  if (ext == ".trc") data = read_trc(path);
  else if (ext == ".c3d") data = read_c3d(path);
  else if (ext == ".csv") data = read_csv(path);
  else fail_in_file(path, "unknown marker file type '" + path.extension().string() + "': expected .trc, .c3d or .csv");
  check_plausible(data, path);
  return data;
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

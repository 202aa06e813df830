// 3-D marker trajectories as motion-capture systems record them, and the file formats
// they come in (docs/marker-formats.md). Every reader returns millimetres.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace speechface::markers {

struct MarkerData {
  std::vector<std::string> labels;
  double rate = 0;      // frames per second
  int first_frame = 1;  // the file's number of the first frame (TRC and C3D count from 1)
  std::string units = "mm";
  int frames = 0;
  // frames * labels.size() positions, frame-major; a NaN coordinate marks a gap.
  std::vector<Eigen::Vector3d> positions;

  Eigen::Vector3d& at(int frame, int marker) { return positions[index(frame, marker)]; }
  const Eigen::Vector3d& at(int frame, int marker) const { return positions[index(frame, marker)]; }
  int marker_count() const { return static_cast<int>(labels.size()); }
  int marker_index(std::string_view name) const;  // -1 if absent
  bool valid(int frame, int marker) const { return !at(frame, marker).hasNaN(); }
  double duration() const { return rate > 0 ? frames / rate : 0.0; }  // seconds

  // Sizes `positions` for `frames` x labels.size(), every position a gap.
  void resize(int frame_count);

 private:
  size_t index(int frame, int marker) const {
    return static_cast<size_t>(frame) * labels.size() + static_cast<size_t>(marker);
  }
};

// The gap value: a position no marker can have.
Eigen::Vector3d gap_position();

// Reads by extension: .trc, .c3d, .csv (case-insensitive). Errors name the file and
// the place (line or byte offset) and say what was expected. Whatever the format, a rate
// outside (0, kMaxMarkerRate] Hz, a first frame outside 0..kMaxFirstFrame or an infinite
// coordinate is refused (NaN is a gap).
inline constexpr double kMaxMarkerRate = 10000.0;  // Hz; capture systems run at up to a few kHz
inline constexpr int kMaxFirstFrame = 100000000;
MarkerData read_markers(const std::filesystem::path& path);

MarkerData read_trc(const std::filesystem::path& path);
MarkerData read_csv(const std::filesystem::path& path);

// Writes the OpenSim / Motion Analysis TRC layout atomically; numbers are written in
// their shortest exact form, so reading the file back gives the same doubles.
void write_trc(const std::filesystem::path& path, const MarkerData& data);

// Millimetres per unit for "mm", "cm", "m" (case-insensitive, surrounding spaces ignored);
// 0 for anything else.
double millimetres_per_unit(std::string_view units);

// Scales every position to millimetres and sets units = "mm"; `where` names the
// source for the error when the units are unknown.
void convert_to_millimetres(MarkerData& data, const std::string& where);

}  // namespace speechface::markers

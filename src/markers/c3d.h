// C3D, the motion-capture standard (https://www.c3d.org): header, parameter section and
// 3-D point data of Intel, DEC (VAX floats) and MIPS (big-endian) files, integer and
// float storage. Analog samples are skipped. Notes in docs/marker-formats.md.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "markers/markers.h"

namespace speechface::markers {

enum class C3dProcessor { intel = 84, dec = 85, mips = 86 };
const char* c3d_processor_name(C3dProcessor p);  // "Intel", "DEC", "MIPS"

// What the header and the parameters say, and how much point data the file holds.
struct C3dInfo {
  C3dProcessor processor = C3dProcessor::intel;
  bool float_storage = true;  // POINT:SCALE < 0
  double scale = 1;           // POINT:SCALE as stored
  int points = 0;
  int analog_values_per_frame = 0;  // all channels x samples per 3-D frame (skipped)
  int first_frame = 1;              // the header's, counted from 1 (ezc3d counts from 0)
  int declared_frames = 0;          // the header's range, or POINT:(LONG_)FRAMES beyond 65535
  int complete_frames_in_file = 0;  // how many frames the file's length really holds
  double rate = 0;                  // POINT:RATE, else the header's
  std::string units = "mm";         // POINT:UNITS as stored
  std::vector<std::string> labels;  // POINT:LABELS, LABELS2, ...
  long data_offset = 0;             // byte offset of the first frame
  long frame_bytes = 0;
};

C3dInfo read_c3d_info(const std::filesystem::path& path);

struct C3dReadOptions {
  // A file shorter than its header promises is an error unless this is set; then the
  // complete frames are returned (`markers info` uses it to describe such files).
  bool keep_complete_frames = false;
};

// Points in millimetres; a negative residual word marks a gap.
MarkerData read_c3d(const std::filesystem::path& path, const C3dReadOptions& options = {});

struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::intel;
  bool float_storage = true;
  double integer_scale = 0;  // integer storage: mm per count; 0 picks one from the data
};

// Writes points only (no analog), atomically; more than 255 labels go to LABELS2, ...
void write_c3d(const std::filesystem::path& path, const MarkerData& data, const C3dWriteOptions& options = {});

// DEC's VAX F floating point, from and to the 4 bytes as stored in the file.
float vax_to_float(const unsigned char bytes[4]);
void float_to_vax(float value, unsigned char bytes[4]);

}  // namespace speechface::markers

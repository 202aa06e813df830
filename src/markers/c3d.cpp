// C3D reader and writer. The layout (C3D User Guide, c3d.org):
//   block 1 (512 bytes): header. Byte 0: first parameter block (1-based); byte 1: 0x50.
//     Words (16-bit, 0-based word index): 1 points, 2 analog values per frame, 3 first
//     frame, 4 last frame, 6-7 scale (float), 8 data start block, 9 analog samples per
//     frame, 10-11 frame rate (float).
//   parameter section: 4 bytes (2 reserved, block count, processor 84/85/86), then
//     records: i8 name length (negative = locked, 0 = end), i8 group id (negative = a
//     group, positive = a parameter of that group), name, i16 offset to the next record
//     (counted from this field, 0 = last); a parameter then has i8 type (-1 char, 1 byte,
//     2 int16, 4 float), u8 dimension count, u8 dimensions, the data, description.
//   point data: per frame, per point x y z and a residual word (int16 or float), then
//     the frame's analog values.
#include "markers/c3d.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"

namespace speechface::markers {

const char* c3d_processor_name(C3dProcessor p) {
  switch (p) {
    case C3dProcessor::intel: return "Intel";
    case C3dProcessor::dec: return "DEC";
    case C3dProcessor::mips: return "MIPS";
  }
  return "unknown";
}

float vax_to_float(const unsigned char bytes[4]) {
  // VAX F: 16-bit little-endian words, the first holding sign, 8-bit exponent (bias 128)
  // and the top 7 fraction bits; value = 0.1fraction (binary) x 2^(exponent - 128).
  const uint32_t word0 = bytes[0] | (uint32_t{bytes[1]} << 8);
  const uint32_t word1 = bytes[2] | (uint32_t{bytes[3]} << 8);
  const bool negative = (word0 & 0x8000u) != 0;
  const int exponent = static_cast<int>((word0 >> 7) & 0xffu);
  if (exponent == 0) return negative ? std::nanf("") : 0.0f;  // sign + zero exponent: reserved operand
  const uint32_t mantissa = 0x800000u | ((word0 & 0x7fu) << 16) | word1;  // 24 bits with the hidden bit
  const double value = std::ldexp(static_cast<double>(mantissa), exponent - 128 - 24);
  return static_cast<float>(negative ? -value : value);
}

void float_to_vax(float value, unsigned char bytes[4]) {
  std::memset(bytes, 0, 4);
  if (value == 0.0f || !std::isfinite(value)) return;  // VAX has no infinities; 0 is all zero bits
  int exponent = 0;
  const double fraction = std::frexp(std::abs(static_cast<double>(value)), &exponent);  // [0.5, 1)
  const int vax_exponent = exponent + 128;
  if (vax_exponent <= 0) return;  // below the VAX range: zero
  if (vax_exponent > 255) throw Error("value " + std::to_string(value) + " is beyond the VAX float range");
  const uint32_t mantissa = static_cast<uint32_t>(std::ldexp(fraction, 24)) & 0x7fffffu;
  const uint32_t word0 = (value < 0 ? 0x8000u : 0u) | (static_cast<uint32_t>(vax_exponent) << 7) | (mantissa >> 16);
  const uint32_t word1 = mantissa & 0xffffu;
  bytes[0] = static_cast<unsigned char>(word0 & 0xff);
  bytes[1] = static_cast<unsigned char>(word0 >> 8);
  bytes[2] = static_cast<unsigned char>(word1 & 0xff);
  bytes[3] = static_cast<unsigned char>(word1 >> 8);
}

namespace {

constexpr long kBlock = 512;
constexpr unsigned char kC3dKey = 0x50;

// Bounds-checked, processor-aware reads from the file's bytes; every failure names the
// file, the byte offset and what was expected there.
class Bytes {
 public:
  Bytes(std::filesystem::path path, std::vector<unsigned char> data) : path_(std::move(path)), data_(std::move(data)) {}

  const std::filesystem::path& path() const { return path_; }
  long size() const { return static_cast<long>(data_.size()); }
  void set_processor(C3dProcessor p) { processor_ = p; }
  C3dProcessor processor() const { return processor_; }

  [[noreturn]] void fail(long offset, const std::string& message) const {
    fail_in_file(path_, "byte " + std::to_string(offset) + ": " + message);
  }
  void need(long offset, long count, const char* what) const {
    if (offset < 0 || offset + count > size())
      fail(offset, std::string("the file ends at byte ") + std::to_string(size()) + ", expected " + what);
  }
  unsigned char u8(long offset, const char* what) const {
    need(offset, 1, what);
    return data_[static_cast<size_t>(offset)];
  }
  signed char i8(long offset, const char* what) const { return static_cast<signed char>(u8(offset, what)); }
  uint16_t u16(long offset, const char* what) const {
    need(offset, 2, what);
    const unsigned char* b = &data_[static_cast<size_t>(offset)];
    return processor_ == C3dProcessor::mips ? static_cast<uint16_t>((b[0] << 8) | b[1])
                                            : static_cast<uint16_t>(b[0] | (b[1] << 8));
  }
  int16_t i16(long offset, const char* what) const { return static_cast<int16_t>(u16(offset, what)); }
  float f32(long offset, const char* what) const {
    need(offset, 4, what);
    const unsigned char* b = &data_[static_cast<size_t>(offset)];
    switch (processor_) {
      case C3dProcessor::dec: return vax_to_float(b);
      case C3dProcessor::mips:
        return std::bit_cast<float>(static_cast<uint32_t>((uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) |
                                                          (uint32_t{b[2]} << 8) | b[3]));
      case C3dProcessor::intel: break;
    }
    return std::bit_cast<float>(static_cast<uint32_t>(b[0] | (uint32_t{b[1]} << 8) | (uint32_t{b[2]} << 16) |
                                                      (uint32_t{b[3]} << 24)));
  }
  std::string text(long offset, long count, const char* what) const {
    need(offset, count, what);
    return std::string(reinterpret_cast<const char*>(&data_[static_cast<size_t>(offset)]), static_cast<size_t>(count));
  }

 private:
  std::filesystem::path path_;
  std::vector<unsigned char> data_;
  C3dProcessor processor_ = C3dProcessor::intel;
};

Bytes load(const std::filesystem::path& path) {
  const std::string bytes = read_file(path, "the C3D file", kMaxImageFileBytes);
  std::vector<unsigned char> data(bytes.begin(), bytes.end());
  return Bytes(path, std::move(data));
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim_padding(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  size_t start = 0;
  while (start < s.size() && s[start] == ' ') ++start;
  return s.substr(start);
}

struct Parameter {
  int type = 0;  // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  long data_offset = 0;
  long record_offset = 0;
  long count() const {
    long n = 1;
    for (int d : dims) n *= d;
    return n;
  }
};

class Parameters {
 public:
  Parameters(const Bytes& bytes, long section_start);

  const Parameter* find(const std::string& group_and_name) const {
    const auto it = params_.find(group_and_name);
    return it == params_.end() ? nullptr : &it->second;
  }
  std::optional<double> number(const std::string& key, bool unsigned_int16 = false) const {
    const Parameter* p = find(key);
    if (!p || p->count() < 1) return std::nullopt;
    switch (p->type) {
      case 1: return bytes_.u8(p->data_offset, "a byte parameter value");
      case 2:
        return unsigned_int16 ? static_cast<double>(bytes_.u16(p->data_offset, "an integer parameter value"))
                              : static_cast<double>(bytes_.i16(p->data_offset, "an integer parameter value"));
      case 4: return bytes_.f32(p->data_offset, "a float parameter value");
      default: bytes_.fail(p->record_offset, key + ": expected a number, found a text parameter");
    }
  }
  // A character parameter as its strings: dims [length] is one string, [length, n] n.
  std::vector<std::string> strings(const std::string& key) const {
    const Parameter* p = find(key);
    if (!p) return {};
    if (p->type != -1) bytes_.fail(p->record_offset, key + ": expected a character parameter");
    if (p->dims.empty()) return {trim_padding(bytes_.text(p->data_offset, 1, "text parameter data"))};
    const long length = p->dims[0];
    long n = 1;
    for (size_t i = 1; i < p->dims.size(); ++i) n *= p->dims[i];
    std::vector<std::string> out;
    for (long i = 0; i < n; ++i)
      out.push_back(trim_padding(bytes_.text(p->data_offset + i * length, length, "text parameter data")));
    return out;
  }

 private:
  const Bytes& bytes_;
  std::map<std::string, Parameter> params_;  // "GROUP:NAME", upper case
};

Parameters::Parameters(const Bytes& bytes, long section_start) : bytes_(bytes) {
  const long blocks = bytes.u8(section_start + 2, "the parameter block count");
  // A broken block count must not hide parameters: read to the end of the file then.
  if (blocks > 0) bytes.need(section_start, blocks * kBlock, "the parameter section's blocks");
  const long section_end = blocks > 0 ? section_start + blocks * kBlock : bytes.size();
  std::map<int, std::string> group_names;
  std::vector<std::pair<int, std::pair<std::string, Parameter>>> pending;
  long at = section_start + 4;
  while (at + 2 <= section_end) {
    const int name_length = std::abs(static_cast<int>(bytes.i8(at, "a parameter name length")));
    if (name_length == 0) break;
    const int group_id = bytes.i8(at + 1, "a group id");
    if (group_id == 0) bytes.fail(at + 1, "expected a non-zero group id");
    // Names are ASCII letters, digits and '_' by the format; other bytes (a damaged file)
    // become '?' so that messages quoting the name stay readable, NULs included.
    std::string name = upper(bytes.text(at + 2, name_length, "a parameter name"));
    for (char& c : name)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    const long offset_field = at + 2 + name_length;
    const int16_t next = bytes.i16(offset_field, "the offset to the next parameter");
    if (group_id < 0) {
      group_names[-group_id] = name;
    } else {
      Parameter p;
      p.record_offset = at;
      p.type = bytes.i8(offset_field + 2, "a parameter type");
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        bytes.fail(offset_field + 2, "parameter " + name + ": expected type -1, 1, 2 or 4, found " + std::to_string(p.type));
      // The C3D format allows up to 7 dimensions of up to 255 each, so counts fit a long;
      // more (a damaged or hostile file) would overflow the element count.
      const int ndims = bytes.u8(offset_field + 3, "a dimension count");
      if (ndims > 7)
        bytes.fail(offset_field + 3, "parameter " + name + ": expected at most 7 dimensions, found " + std::to_string(ndims));
      for (int d = 0; d < ndims; ++d) p.dims.push_back(bytes.u8(offset_field + 4 + d, "a parameter dimension"));
      p.data_offset = offset_field + 4 + ndims;
      bytes.need(p.data_offset, p.count() * std::abs(p.type), "parameter data");
      pending.push_back({group_id, {name, p}});
    }
    if (next == 0) break;
    if (next < 0) bytes.fail(offset_field, "expected a positive offset to the next parameter");
    at = offset_field + next;
  }
  for (auto& [group_id, entry] : pending) {
    const auto group = group_names.find(group_id);
    // A parameter of an undeclared group is kept under a numbered name: harmless.
    std::string key = group == group_names.end() ? "#" : group->second;
    if (group == group_names.end()) key += std::to_string(group_id);
    key += ':';
    key += entry.first;
    params_.emplace(std::move(key), entry.second);
  }
}

struct Layout {
  C3dInfo info;
  Bytes bytes;
};

Layout read_layout(const std::filesystem::path& path) {
  Bytes bytes = load(path);
  if (bytes.size() < kBlock) bytes.fail(bytes.size(), "the file ends inside the 512-byte C3D header");
  const long parameter_block = bytes.u8(0, "the parameter block number");
  if (bytes.u8(1, "the C3D key") != kC3dKey)
    bytes.fail(1, "expected the C3D key 0x50 (80), found " + std::to_string(bytes.u8(1, "")) + ": not a C3D file");
  if (parameter_block < 2) bytes.fail(0, "expected the parameter section's block number (2 or more)");
  const long section = (parameter_block - 1) * kBlock;
  // The section's first two bytes are reserved: most writers repeat 1 and 0x50 there,
  // Qualisys writes 0 and 0. Neither is checked.
  const int processor = bytes.u8(section + 3, "the processor type");
  if (processor != 84 && processor != 85 && processor != 86)
    bytes.fail(section + 3,
               "expected processor type 84 (Intel), 85 (DEC) or 86 (MIPS), found " + std::to_string(processor));
  bytes.set_processor(static_cast<C3dProcessor>(processor));
  const Parameters params(bytes, section);

  C3dInfo info;
  info.processor = bytes.processor();
  const int header_points = bytes.u16(2, "the point count");
  info.analog_values_per_frame = bytes.u16(4, "the analog value count");
  info.first_frame = bytes.u16(6, "the first frame");
  const int header_last = bytes.u16(8, "the last frame");
  const double header_scale = bytes.f32(12, "the scale factor");
  const int header_data_block = bytes.u16(16, "the data start block");
  const double header_rate = bytes.f32(20, "the frame rate");

  info.points = header_points;
  if (const auto used = params.number("POINT:USED", true); used && static_cast<int>(*used) != header_points)
    bytes.fail(2, "the header's " + std::to_string(header_points) + " points disagree with POINT:USED = " +
                      std::to_string(static_cast<int>(*used)));
  info.scale = params.number("POINT:SCALE").value_or(header_scale);
  if (info.scale == 0 || !std::isfinite(info.scale))
    bytes.fail(12, "expected a non-zero POINT:SCALE (negative: float storage, positive: integer units)");
  info.float_storage = info.scale < 0;
  info.rate = params.number("POINT:RATE").value_or(header_rate);
  if (!(info.rate > 0)) bytes.fail(20, "expected a positive point rate (header or POINT:RATE)");
  const long data_block = static_cast<long>(params.number("POINT:DATA_START", true).value_or(header_data_block));
  if (data_block < 2) bytes.fail(16, "expected the data start block (2 or more)");
  info.data_offset = (data_block - 1) * kBlock;
  const long value_bytes = info.float_storage ? 4 : 2;
  info.frame_bytes = (4L * info.points + info.analog_values_per_frame) * value_bytes;
  const long available = std::max(0L, bytes.size() - info.data_offset);
  // The header's range is the count; its 16-bit last frame cannot count beyond 65535,
  // where POINT:LONG_FRAMES (float) or POINT:FRAMES (read unsigned) take over when the
  // header is saturated or the file really holds their larger count.
  const int header_frames = header_last >= info.first_frame ? header_last - info.first_frame + 1 : 0;
  std::optional<double> parameter_frames = params.number("POINT:LONG_FRAMES");
  if (!parameter_frames) parameter_frames = params.number("POINT:FRAMES", true);
  info.declared_frames = header_frames;
  const bool header_saturated = header_last == 65535 || header_frames == 0;
  const bool file_holds_more = parameter_frames && *parameter_frames > header_frames && info.frame_bytes > 0 &&
                               available / info.frame_bytes >= static_cast<long>(*parameter_frames);
  if (parameter_frames && (header_saturated || file_holds_more))
    info.declared_frames = static_cast<int>(*parameter_frames);
  info.complete_frames_in_file =
      info.frame_bytes > 0 ? static_cast<int>(std::min<long>(available / info.frame_bytes, info.declared_frames))
                           : info.declared_frames;

  // Labels: LABELS, then LABELS2, LABELS3, ... for files with more than 255 points.
  info.labels = params.strings("POINT:LABELS");
  for (int k = 2; static_cast<int>(info.labels.size()) < info.points; ++k) {
    const std::vector<std::string> more = params.strings("POINT:LABELS" + std::to_string(k));
    if (more.empty()) break;
    info.labels.insert(info.labels.end(), more.begin(), more.end());
  }
  info.labels.resize(static_cast<size_t>(info.points));
  for (int i = 0; i < info.points; ++i)  // unnamed points get the name C3D tools show
    if (info.labels[static_cast<size_t>(i)].empty()) info.labels[static_cast<size_t>(i)] = "point" + std::to_string(i + 1);

  const std::vector<std::string> units = params.strings("POINT:UNITS");
  info.units = units.empty() || units[0].empty() ? "mm" : units[0];
  for (const std::string& u : units)
    if (!u.empty() && u != info.units)
      fail_in_file(path, "POINT:UNITS mixes '" + info.units + "' and '" + u + "': expected one unit for all points");
  return {std::move(info), std::move(bytes)};
}

}  // namespace

C3dInfo read_c3d_info(const std::filesystem::path& path) { return read_layout(path).info; }

MarkerData read_c3d(const std::filesystem::path& path, const C3dReadOptions& options) {
  const Layout layout = read_layout(path);
  const C3dInfo& info = layout.info;
  const Bytes& bytes = layout.bytes;
  if (info.complete_frames_in_file < info.declared_frames && !options.keep_complete_frames)
    bytes.fail(bytes.size(), "truncated: expected " + std::to_string(info.declared_frames) + " frames of " +
                                 std::to_string(info.frame_bytes) + " bytes from byte " +
                                 std::to_string(info.data_offset) + ", the file holds " +
                                 std::to_string(info.complete_frames_in_file));

  MarkerData data;
  data.labels = info.labels;
  data.rate = info.rate;
  data.first_frame = info.first_frame;
  data.units = info.units;
  data.resize(info.complete_frames_in_file);
  const double integer_scale = std::abs(info.scale);
  for (int f = 0; f < data.frames; ++f) {
    long at = info.data_offset + f * info.frame_bytes;
    for (int m = 0; m < info.points; ++m) {
      Eigen::Vector3d p;
      double residual = 0;
      if (info.float_storage) {
        for (int axis = 0; axis < 3; ++axis) p[axis] = bytes.f32(at + 4 * axis, "a point coordinate");
        residual = bytes.f32(at + 12, "a residual word");
        at += 16;
      } else {
        for (int axis = 0; axis < 3; ++axis) p[axis] = bytes.i16(at + 2 * axis, "a point coordinate") * integer_scale;
        residual = bytes.i16(at + 6, "a residual word");
        at += 8;
      }
      if (residual >= 0 && p.allFinite()) data.at(f, m) = p;
    }
  }
  convert_to_millimetres(data, path.string() + ": POINT:UNITS");
  return data;
}

namespace {

// Little helpers to lay out a C3D in memory in the chosen processor's byte order.
class Writer {
 public:
  explicit Writer(C3dProcessor p) : processor_(p) {}
  std::vector<unsigned char>& bytes() { return out_; }
  long size() const { return static_cast<long>(out_.size()); }
  void u8(int v) { out_.push_back(static_cast<unsigned char>(v)); }
  void i8(int v) { out_.push_back(static_cast<unsigned char>(static_cast<signed char>(v))); }
  void u16(int v) {
    const auto w = static_cast<uint16_t>(v);
    if (processor_ == C3dProcessor::mips) {
      u8(w >> 8);
      u8(w & 0xff);
    } else {
      u8(w & 0xff);
      u8(w >> 8);
    }
  }
  void f32(float v) {
    unsigned char b[4];
    if (processor_ == C3dProcessor::dec) {
      float_to_vax(v, b);
    } else {
      const uint32_t bits = std::bit_cast<uint32_t>(v);
      for (int i = 0; i < 4; ++i)
        b[processor_ == C3dProcessor::mips ? 3 - i : i] = static_cast<unsigned char>((bits >> (8 * i)) & 0xff);
    }
    out_.insert(out_.end(), b, b + 4);
  }
  void text(const std::string& s, size_t width) {
    for (size_t i = 0; i < width; ++i) out_.push_back(static_cast<unsigned char>(i < s.size() ? s[i] : ' '));
  }
  void pad_to_block() {
    while (out_.size() % kBlock != 0) out_.push_back(0);
  }

 private:
  C3dProcessor processor_;
  std::vector<unsigned char> out_;
};

struct ParamValue {
  std::string name;
  int type;  // -1, 2, 4
  std::vector<int> dims;
  std::vector<double> numbers;
  std::vector<std::string> strings;
};

void write_group(Writer& w, int id, const std::string& name, bool last) {
  w.i8(static_cast<int>(name.size()));
  w.i8(-id);
  w.text(name, name.size());
  w.u16(last ? 0 : 3);  // offset field (2) + description length (1)
  w.u8(0);
}

void write_parameter(Writer& w, int group, const ParamValue& p, bool last) {
  w.i8(static_cast<int>(p.name.size()));
  w.i8(group);
  w.text(p.name, p.name.size());
  long count = 1;
  for (int d : p.dims) count *= d;
  const long data_bytes = count * std::abs(p.type);
  w.u16(last ? 0 : static_cast<int>(2 + 1 + 1 + static_cast<long>(p.dims.size()) + data_bytes + 1));
  w.i8(p.type);
  w.u8(static_cast<int>(p.dims.size()));
  for (int d : p.dims) w.u8(d);
  if (p.type == -1) {
    const size_t width = p.dims.empty() ? 1 : static_cast<size_t>(p.dims[0]);
    for (const std::string& s : p.strings) w.text(s, width);
  } else {
    for (double v : p.numbers) p.type == 2 ? w.u16(static_cast<int>(v)) : w.f32(static_cast<float>(v));
  }
  w.u8(0);
}

}  // namespace

void write_c3d(const std::filesystem::path& path, const MarkerData& data, const C3dWriteOptions& options) {
  const int points = data.marker_count();
  if (!(data.rate > 0)) fail_in_file(path, "cannot write C3D: the marker rate must be positive");
  if (points > 65535 || data.first_frame < 1 || data.first_frame + data.frames - 1 > 65535)
    fail_in_file(path, "cannot write C3D: points and frame numbers must fit 16 bits (1..65535)");
  if (data.positions.size() != static_cast<size_t>(data.frames) * data.labels.size())
    fail_in_file(path, "cannot write C3D: positions do not hold frames x markers entries");

  double scale = -1.0;  // float storage: |scale| only weighs the residual
  if (!options.float_storage) {
    double largest = 0;
    for (const Eigen::Vector3d& p : data.positions)
      if (!p.hasNaN()) largest = std::max(largest, p.cwiseAbs().maxCoeff());
    scale = options.integer_scale > 0 ? options.integer_scale : std::max(largest / 32000.0, 1e-3);
    scale = static_cast<float>(scale);  // the file holds it as a float: round with what a reader sees
    if (largest / scale > 32767) fail_in_file(path, "cannot write C3D: integer_scale too small for the data");
  }

  // Parameters: POINT and an empty ANALOG group, labels 255 to a parameter.
  std::vector<ParamValue> point_params = {
      {"USED", 2, {}, {static_cast<double>(points)}, {}},
      {"SCALE", 4, {}, {scale}, {}},
      {"RATE", 4, {}, {data.rate}, {}},
      {"DATA_START", 2, {}, {0}, {}},  // patched below
      {"FRAMES", 2, {}, {static_cast<double>(data.frames)}, {}},
      {"UNITS", -1, {static_cast<int>(std::max<size_t>(data.units.size(), 1))}, {}, {data.units}},
  };
  size_t label_width = 1;
  for (const std::string& l : data.labels) label_width = std::max(label_width, l.size());
  if (label_width > 255) fail_in_file(path, "cannot write C3D: marker names must be at most 255 characters");
  for (size_t start = 0, k = 1; start < data.labels.size() || k == 1; start += 255, ++k) {
    const size_t n = std::min<size_t>(255, data.labels.size() - start);
    ParamValue labels{k == 1 ? "LABELS" : "LABELS" + std::to_string(k), -1,
                      {static_cast<int>(label_width), static_cast<int>(n)}, {}, {}};
    labels.strings.assign(data.labels.begin() + static_cast<long>(start), data.labels.begin() + static_cast<long>(start + n));
    point_params.push_back(labels);
    if (start + n >= data.labels.size()) break;
  }

  const int analog_count = 0;
  const auto build_parameters = [&](int data_start_block) {
    Writer w(options.processor);
    w.u8(1);
    w.u8(kC3dKey);
    w.u8(0);  // block count, patched below
    w.u8(static_cast<int>(options.processor));
    write_group(w, 1, "POINT", false);
    point_params[3].numbers = {static_cast<double>(data_start_block)};
    for (const ParamValue& p : point_params) write_parameter(w, 1, p, false);
    write_group(w, 2, "ANALOG", false);
    write_parameter(w, 2, {"USED", 2, {}, {static_cast<double>(analog_count)}, {}}, false);
    write_parameter(w, 2, {"RATE", 4, {}, {data.rate}, {}}, true);
    w.pad_to_block();
    w.bytes()[2] = static_cast<unsigned char>(w.size() / kBlock);
    return w;
  };
  Writer probe = build_parameters(0);
  const long parameter_blocks = probe.size() / kBlock;
  if (parameter_blocks > 255) fail_in_file(path, "cannot write C3D: too many parameters for 255 blocks");
  const int data_start = static_cast<int>(2 + parameter_blocks);
  Writer parameters = build_parameters(data_start);

  Writer file(options.processor);
  file.u8(2);
  file.u8(kC3dKey);
  file.u16(points);
  file.u16(analog_count);
  file.u16(data.first_frame);
  file.u16(data.first_frame + data.frames - 1);
  file.u16(0);  // maximum interpolation gap
  file.f32(static_cast<float>(scale));
  file.u16(data_start);
  file.u16(0);  // analog samples per frame
  file.f32(static_cast<float>(data.rate));
  file.pad_to_block();
  file.bytes().insert(file.bytes().end(), parameters.bytes().begin(), parameters.bytes().end());
  for (int f = 0; f < data.frames; ++f)
    for (int m = 0; m < points; ++m) {
      const Eigen::Vector3d& p = data.at(f, m);
      const bool gap = p.hasNaN();
      if (options.float_storage) {
        for (int axis = 0; axis < 3; ++axis) file.f32(gap ? 0.0f : static_cast<float>(p[axis]));
        file.f32(gap ? -1.0f : 0.0f);
      } else {
        for (int axis = 0; axis < 3; ++axis) file.u16(gap ? 0 : static_cast<int>(std::lround(p[axis] / scale)));
        file.u16(gap ? -1 : 0);
      }
    }
  file.pad_to_block();
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(file.bytes().data()), file.bytes().size()));
}

}  // namespace speechface::markers

#include "render/exr.h"

#include <Imath/half.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <cstdlib>
#include <ctime>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "core/version.h"

namespace speechface::render {

namespace {
constexpr float kMaxHalf = 65504.0f;

std::string reproducible_date_time() {
  std::time_t t = 0;
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) t = static_cast<std::time_t>(std::atoll(epoch));
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &utc);
  return text;
}

// One part's channels (`spec`'s, from `first` on in `image`) as the file stores them, packed
// pixel by pixel in the spec's per-channel types (OpenImageIO's native layout): half, or
// float. Converted here rather than by OpenImageIO, whose conversion of mixed
// channel types runs channel by channel through its generic path: with the checks below it
// was a fifth of a render job's CPU time (docs/benchmarks.md). Half floats end at 65504: a
// larger value would be stored as infinity, so it is clamped (counted in `clamped`); a
// non-finite one means the scene's numbers overflowed, and is refused. Float channels (depth,
// ids) are stored as they are.
std::vector<unsigned char> native_part(const std::filesystem::path& path, const Image& image, size_t first,
                                       const OIIO::ImageSpec& spec, size_t& clamped) {
  const size_t nc = image.channels.size(), pixel_count = static_cast<size_t>(image.width) * image.height;
  const size_t count = static_cast<size_t>(spec.nchannels);
  std::vector<char> as_float(count);
  std::vector<size_t> offset(count);
  size_t pixel_bytes = 0;
  for (size_t c = 0; c < count; ++c) {
    as_float[c] = spec.channelformat(static_cast<int>(c)) == OIIO::TypeDesc::FLOAT;
    offset[c] = pixel_bytes;
    pixel_bytes += as_float[c] ? sizeof(float) : sizeof(Imath::half);
  }
  std::vector<unsigned char> bytes(pixel_count * pixel_bytes);
  unsigned char* out = bytes.data();
  for (size_t i = 0; i < pixel_count; ++i, out += pixel_bytes) {
    const float* in = image.pixels.data() + i * nc + first;
    for (size_t c = 0; c < count; ++c) {
      float v = in[c];
      if (as_float[c]) {
        std::memcpy(out + offset[c], &v, sizeof v);
        continue;
      }
      if (!std::isfinite(v))
        throw Error(FileLoc{path.string()}, "channel " + image.channels[first + c] +
                                                " holds a non-finite value at pixel " + std::to_string(i) +
                                                ": nothing written (docs/reliability.md)");
      if (std::abs(v) > kMaxHalf) {
        v = std::copysign(kMaxHalf, v);
        ++clamped;
      }
      const Imath::half h(v);
      std::memcpy(out + offset[c], &h, sizeof h);
    }
  }
  return bytes;
}
}  // namespace

int Image::channel_index(const std::string& name) const {
  auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : static_cast<int>(it - channels.begin());
}

void write_exr(const std::filesystem::path& path, const Image& image, const ExrOptions& options) {
  const size_t nc = image.channels.size();
  if (image.width <= 0 || image.height <= 0 || nc == 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * nc)
    throw Error("internal: malformed image for " + path.string());

  // One header per part; every part carries the frame's metadata.
  std::vector<std::pair<std::string, std::vector<std::string>>> parts = options.parts;
  if (parts.empty()) parts.push_back({"", image.channels});
  std::vector<OIIO::ImageSpec> specs;
  std::vector<int> first_channel;
  int next = 0;
  for (const auto& [name, channels] : parts) {
    if (channels.empty() || next + static_cast<int>(channels.size()) > static_cast<int>(nc) ||
        !std::equal(channels.begin(), channels.end(), image.channels.begin() + next))
      throw Error("internal: EXR part '" + name + "' does not match the image's channels for " + path.string());
    first_channel.push_back(next);
    next += static_cast<int>(channels.size());
    OIIO::ImageSpec spec(image.width, image.height, static_cast<int>(channels.size()), OIIO::TypeDesc::HALF);
    spec.channelnames = channels;
    spec.channelformats.clear();
    for (const std::string& c : channels) {
      const bool is_float = std::find(options.float_channels.begin(), options.float_channels.end(), c) !=
                            options.float_channels.end();
      spec.channelformats.push_back(is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
    }
    // `channels` passed in, not captured: clang before 16 cannot capture a structured binding.
    auto index_in_part = [](const std::vector<std::string>& names, const std::string& c) {
      auto it = std::find(names.begin(), names.end(), c);
      return it == names.end() ? -1 : static_cast<int>(it - names.begin());
    };
    spec.alpha_channel = index_in_part(channels, options.alpha_channel);
    spec.z_channel = index_in_part(channels, options.depth_channel);
    spec.attribute("compression", options.compression);
    // OpenEXR files carry a DateTime that OIIO fills with the wall clock when absent,
    // which would make two renders of one scene differ. Renders are deterministic, so
    // the stamp is SOURCE_DATE_EPOCH (the reproducible-builds convention), else 1970.
    spec.attribute("DateTime", reproducible_date_time());
    if (!name.empty()) spec.attribute("oiio:subimagename", name);
    for (const auto& [key, value] : options.metadata) spec.attribute(key, value);
    for (const auto& [key, m] : options.matrices)
      spec.attribute(key, OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::MATRIX44), m.data());
    for (const auto& [key, value] : options.floats) spec.attribute(key, value);
    specs.push_back(std::move(spec));
  }
  if (next != static_cast<int>(nc)) throw Error("internal: EXR parts leave channels out of " + path.string());

  // Every part converted before anything is encoded: a refused value leaves nothing written.
  std::vector<std::vector<unsigned char>> native;
  size_t clamped = 0;
  for (size_t p = 0; p < specs.size(); ++p)
    native.push_back(native_part(path, image, static_cast<size_t>(first_channel[p]), specs[p], clamped));
  if (clamped > 0) {
    static std::atomic<bool> warned{false};
    if (!warned.exchange(true))
      std::fprintf(stderr, "render: warning: %s: %zu value(s) above half-float's 65504 clamped to it (lights or "
                           "background too bright; said once per render)\n", path.c_str(), clamped);
  }

  // One part: encode in memory, then write the bytes ourselves: OpenEXR's stream writer
  // can leave a short file without an error when the disk fills, and an error from
  // write(2) names the cause (No space left on device). OIIO 2.4 cannot write multi-part
  // files through an IOProxy, so those are written to the temporary name by OpenEXR and
  // read back whole before the rename. Either way the final name appears only complete.
  const bool multipart = specs.size() > 1;
  std::vector<unsigned char> bytes;
  if (!multipart) bytes.reserve(native.front().size());  // compressed, it is smaller: no copies as it grows
  OIIO::Filesystem::IOVecOutput memory(bytes);
  std::optional<AtomicFile> part_file;
  if (multipart) {
    std::error_code ec;
    if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path(), ec);
    part_file.emplace(path);
  }
  const std::string target = multipart ? part_file->temp_path().string() : path.filename().string();
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw Error("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
  if (!multipart && (!out->supports("ioproxy") || !out->set_ioproxy(&memory)))
    throw Error("OpenImageIO's OpenEXR writer cannot write to memory (an IOProxy)");
  if (multipart && !out->supports("multiimage"))
    throw Error("OpenImageIO's OpenEXR writer cannot write multi-part files");
  if (!out->open(target, static_cast<int>(specs.size()), specs.data()))
    throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
  for (size_t p = 0; p < specs.size(); ++p) {
    if (p > 0 && !out->open(target, specs[p], OIIO::ImageOutput::AppendSubimage))
      throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::UNKNOWN, native[p].data()))  // UNKNOWN: the file's own types
      throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
  }
  if (!out->close()) throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
  if (!multipart) {
    if (bytes.empty()) throw Error(FileLoc{path.string()}, "cannot encode: OpenImageIO produced no bytes");
    write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    return;
  }
  // A short file fails here, before it can take the final name.
  const size_t pixel_count = static_cast<size_t>(image.width) * image.height;
  std::vector<float> part_pixels;
  auto in = OIIO::ImageInput::open(part_file->temp_path().string());
  for (size_t p = 0; in && p < specs.size(); ++p) {
    part_pixels.resize(pixel_count * static_cast<size_t>(specs[p].nchannels));
    if (!in->read_image(static_cast<int>(p), 0, 0, specs[p].nchannels, OIIO::TypeDesc::FLOAT, part_pixels.data()))
      throw Error(FileLoc{path.string()}, "the written file does not read back (disk full?): " + in->geterror());
  }
  if (!in) throw Error(FileLoc{path.string()}, "the written file does not read back: " + OIIO::geterror());
  in->close();
  part_file->commit();
}

void check_image_size(const std::filesystem::path& path, int width, int height, int channels) {
  // The header is the file's word, not ours: bound what it makes us allocate.
  const double values = static_cast<double>(width) * height * channels;
  if (width < 1 || height < 1 || channels < 1 || width > kMaxImageSide || height > kMaxImageSide ||
      values > static_cast<double>(kMaxImageValues))
    throw Error(FileLoc{path.string()}, "the header claims " + std::to_string(width) + "x" + std::to_string(height) +
                                            " pixels of " + std::to_string(channels) + " channels; at most " +
                                            std::to_string(kMaxImageSide) + " a side and " +
                                            std::to_string(kMaxImageValues) + " values are read");
}

Image read_image(const std::filesystem::path& path) {
  // A FIFO or /dev/zero would keep OpenImageIO's format probes reading for ever.
  require_regular_file(path, "the image", kMaxImageFileBytes);
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw Error(FileLoc{path.string()}, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  check_image_size(path, spec.width, spec.height, spec.nchannels);
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.channelnames;
  image.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw Error(FileLoc{path.string()}, "cannot decode image: " + in->geterror());
  return image;
}

std::optional<Image> read_complete_frame(const std::filesystem::path& path) {
  try {
    return read_image(path);
  } catch (const Error&) {
    OIIO::geterror();  // clear what OpenImageIO kept of it
    return std::nullopt;
  }
}

std::string openimageio_version() { return std::string("OpenImageIO ") + OIIO_VERSION_STRING; }

std::vector<std::pair<std::string, std::string>> frame_provenance(int frame, const std::string& scene,
                                                                  const std::string& device, const std::string& driver) {
  return {{"speechface:version", kVersion},
          {"speechface:frame", std::to_string(frame)},
          {"speechface:scene", scene},
          {"vulkan:device", device},
          {"vulkan:driver", driver}};
}

}  // namespace speechface::render

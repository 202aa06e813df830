// Frames out (and back in, for tests and goldens) as OpenEXR through OpenImageIO.
// Writes are atomic: a hidden temporary file renamed into place when complete.
#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace speechface::render {

// Interleaved float pixels, row 0 at the top, `channels.size()` values per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;  // e.g. R G B A Z, N.X N.Y N.Z, albedo.R ...
  std::vector<float> pixels;

  int channel_index(const std::string& name) const;  // -1 when absent
  float at(int x, int y, int channel) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels.size() + channel];
  }
};

struct ExrOptions {
  std::string compression = "zip";  // any OpenEXR compression OIIO knows: none, zip, piz, dwaa ...
  // Channels stored as 32-bit float (depth needs the precision); all others are half.
  std::vector<std::string> float_channels = {"Z"};
  std::string alpha_channel = "A", depth_channel = "Z";  // flagged as such in the header
  // Multi-part: each part's name and its channels (a consecutive run of the image's, in
  // order); empty: one part holding every channel.
  std::vector<std::pair<std::string, std::vector<std::string>>> parts;
  std::vector<std::pair<std::string, std::string>> metadata;  // string attributes
  std::vector<std::pair<std::string, std::array<float, 16>>> matrices;  // M44f attributes (row-major)
  std::vector<std::pair<std::string, float>> floats;                    // float attributes
};

void write_exr(const std::filesystem::path& path, const Image& image, const ExrOptions& options = {});

// The provenance every rendered frame carries, written in one place for the scene renderer
// and the built-in test scene: speechface:version, speechface:frame, speechface:scene (the
// scene file's name, or "builtin:test"), vulkan:device and vulkan:driver ("NAME INFO"). A
// render adds what only it knows (the scene's hash, its objects, cryptomatte) after these.
std::vector<std::pair<std::string, std::string>> frame_provenance(int frame, const std::string& scene,
                                                                  const std::string& device, const std::string& driver);

// Reads every channel as float; throws Error naming the file when it cannot. Only regular
// files of at most kMaxImageFileBytes (core/file.h) are opened, and a header claiming more
// than check_image_size allows is refused before anything is allocated for it.
Image read_image(const std::filesystem::path& path);

inline constexpr int kMaxImageSide = 65536;
inline constexpr long kMaxImageValues = 1L << 30;  // width x height x channels (4 GiB of floats)
void check_image_size(const std::filesystem::path& path, int width, int height, int channels);

// The image when `path` is a regular file that reads back whole, else nothing: what --resume
// keeps (and shows in the preview) and `farm status` counts as present. A truncated file, an
// empty one or a folder is not.
std::optional<Image> read_complete_frame(const std::filesystem::path& path);
inline bool frame_is_complete(const std::filesystem::path& path) { return read_complete_frame(path).has_value(); }

// "OpenImageIO 2.4.7" etc., for `speechface doctor`.
std::string openimageio_version();

}  // namespace speechface::render

#include "render/exr.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>

#include "core/atomic_file.h"
#include "core/error.h"

namespace speechface::render {

namespace {
std::string reproducible_date_time() {
  std::time_t t = 0;
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) t = static_cast<std::time_t>(std::atoll(epoch));
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &utc);
  return text;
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

  OIIO::ImageSpec spec(image.width, image.height, static_cast<int>(nc), OIIO::TypeDesc::HALF);
  spec.channelnames = image.channels;
  spec.channelformats.clear();
  for (const std::string& c : image.channels) {
    bool is_float = std::find(options.float_channels.begin(), options.float_channels.end(), c) !=
                    options.float_channels.end();
    spec.channelformats.push_back(is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
  }
  spec.alpha_channel = image.channel_index(options.alpha_channel);
  spec.z_channel = image.channel_index(options.depth_channel);
  spec.attribute("compression", options.compression);
  // OpenEXR files carry a DateTime that OIIO fills with the wall clock when absent,
  // which would make two renders of one scene differ. Renders are deterministic, so
  // the stamp is SOURCE_DATE_EPOCH (the reproducible-builds convention), else 1970.
  spec.attribute("DateTime", reproducible_date_time());
  for (const auto& [key, value] : options.metadata) spec.attribute(key, value);
  for (const auto& [key, m] : options.matrices)
    spec.attribute(key, OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::MATRIX44), m.data());
  for (const auto& [key, value] : options.floats) spec.attribute(key, value);

  // Encode in memory, then write the bytes ourselves: OpenEXR's stream writer can leave a
  // short file without an error when the disk fills, and an error from write(2) names the
  // cause (No space left on device). The file appears under its final name only whole.
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw Error("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
  if (!out->supports("ioproxy") || !out->set_ioproxy(&memory))
    throw Error("OpenImageIO's OpenEXR writer cannot write to memory (an IOProxy)");
  if (!out->open(path.filename().string(), spec))
    throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
  if (!out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
  if (!out->close()) throw Error(FileLoc{path.string()}, "cannot encode: " + out->geterror());
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image read_image(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw Error(FileLoc{path.string()}, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.channelnames;
  image.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw Error(FileLoc{path.string()}, "cannot decode image: " + in->geterror());
  return image;
}

std::string openimageio_version() { return std::string("OpenImageIO ") + OIIO_VERSION_STRING; }

}  // namespace speechface::render

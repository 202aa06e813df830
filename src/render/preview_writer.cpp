#include "render/preview_writer.h"

#include <Imath/half.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace speechface::render {

unsigned char srgb8(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::lround(s * 255.0f));
}

unsigned char stored_srgb8(float linear) {
  static const std::array<unsigned char, 65536> of_half = [] {
    std::array<unsigned char, 65536> t{};
    for (uint32_t bits = 0; bits < t.size(); ++bits) {
      Imath::half h;
      h.setBits(static_cast<uint16_t>(bits));
      const float v = static_cast<float>(h);
      t[bits] = std::isnan(v) ? 0 : srgb8(v);
    }
    return t;
  }();
  return of_half[Imath::half(linear).bits()];
}

std::string beauty_channel(const std::string& red, char letter) { return red.substr(0, red.size() - 1) + letter; }

PreviewWriter::PreviewWriter(const std::filesystem::path& path, int width, int height, double fps,
                             const std::filesystem::path& audio, const std::string& red)
    : path_(path), width_(width), height_(height), red_(red), file_(path) {
  std::vector<std::string> argv = {"ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
                                   "-s", std::to_string(width) + "x" + std::to_string(height),
                                   "-framerate", std::to_string(fps), "-i", "-"};
  if (!audio.empty()) argv.insert(argv.end(), {"-i", audio.string()});
  // H.264 wants even sizes: pad one pixel of black where a side is odd.
  argv.insert(argv.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                           "-crf", "18", "-threads", "1"});
  if (!audio.empty()) argv.insert(argv.end(), {"-c:a", "aac", "-shortest"});
  argv.insert(argv.end(), {"-f", "mp4", file_.temp_path().string()});
  ffmpeg_ = std::make_unique<PipeToProgram>(argv);
  rgb_.resize(static_cast<size_t>(width) * height * 3);
}

void PreviewWriter::add(const Image& frame) {
  const int r = frame.channel_index(red_), g = frame.channel_index(beauty_channel(red_, 'G')),
            b = frame.channel_index(beauty_channel(red_, 'B'));
  if (r < 0 || g < 0 || b < 0 || frame.width != width_ || frame.height != height_)
    throw Error(path_.string() + ": the preview needs every frame's beauty at " + std::to_string(width_) + "x" +
                std::to_string(height_));
  const size_t n = static_cast<size_t>(width_) * height_, nc = frame.channels.size();
  for (size_t i = 0; i < n; ++i) {
    rgb_[3 * i] = stored_srgb8(frame.pixels[i * nc + static_cast<size_t>(r)]);
    rgb_[3 * i + 1] = stored_srgb8(frame.pixels[i * nc + static_cast<size_t>(g)]);
    rgb_[3 * i + 2] = stored_srgb8(frame.pixels[i * nc + static_cast<size_t>(b)]);
  }
  try {
    ffmpeg_->write(rgb_.data(), rgb_.size());
  } catch (const Error& e) {  // ffmpeg has said why on stderr; say which file it was making
    throw Error(path_.string() + ": the preview could not be written: " + e.what());
  }
}

void PreviewWriter::finish() {
  const int status = ffmpeg_->finish();
  if (status != 0) throw Error(path_.string() + ": ffmpeg failed to encode the preview (exit status " +
                               std::to_string(status) + ")");
  file_.commit();
}

}  // namespace speechface::render

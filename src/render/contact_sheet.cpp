#include "render/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/preview_writer.h"

namespace speechface::render {

namespace {
constexpr double kMargin = 0.06;          // of the head box's larger side, on every side
constexpr long kMaxSheetHeight = 32768;  // a side; PNG readers and viewers give up beyond
}  // namespace

ContactSheet::ContactSheet(std::filesystem::path path, int width, int height, const ContactSheetOptions& options,
                           const std::string& red, const std::string& coverage)
    : path_(std::move(path)), width_(width), height_(height), options_(options), red_(red), coverage_(coverage),
      x0_(width), y0_(height) {
  if (options_.every < 1 || options_.columns < 1 || options_.tile_width < 1)
    throw Error(path_.string() + ": a contact sheet needs every, columns and tile width of at least 1");
}

void ContactSheet::add(const Image& frame) {
  const bool keep = seen_++ % options_.every == 0;
  if (!keep) return;
  const int r = frame.channel_index(red_), g = frame.channel_index(beauty_channel(red_, 'G')),
            b = frame.channel_index(beauty_channel(red_, 'B')),
            a = frame.channel_index(coverage_.empty() ? beauty_channel(red_, 'A') : coverage_);
  if (r < 0 || g < 0 || b < 0 || frame.width != width_ || frame.height != height_)
    throw Error(path_.string() + ": the contact sheet needs every frame's beauty at " + std::to_string(width_) + "x" +
                std::to_string(height_));
  const std::size_t nc = frame.channels.size();
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width_) * height_ * 3);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
      const float* p = &frame.pixels[i * nc];
      rgb[3 * i] = stored_srgb8(p[r]), rgb[3 * i + 1] = stored_srgb8(p[g]), rgb[3 * i + 2] = stored_srgb8(p[b]);
      if (a < 0 || p[a] > 0.0f) {  // without the channel the whole frame is the box
        x0_ = std::min(x0_, x), y0_ = std::min(y0_, y), x1_ = std::max(x1_, x), y1_ = std::max(y1_, y);
      }
    }
  tiles_.push_back(std::move(rgb));
}

void ContactSheet::finish() {
  if (tiles_.empty()) throw Error(path_.string() + ": no frames for the contact sheet");
  // The head's box over the kept frames, with a margin, clipped to the frame; the whole
  // frame when no pixel was covered.
  int x0 = 0, y0 = 0, x1 = width_ - 1, y1 = height_ - 1;
  if (x1_ >= x0_ && y1_ >= y0_) {
    const int margin = static_cast<int>(std::lround(kMargin * std::max(x1_ - x0_ + 1, y1_ - y0_ + 1)));
    x0 = std::max(0, x0_ - margin), y0 = std::max(0, y0_ - margin);
    x1 = std::min(width_ - 1, x1_ + margin), y1 = std::min(height_ - 1, y1_ + margin);
  }
  const int crop_w = x1 - x0 + 1, crop_h = y1 - y0 + 1;
  const int tile_w = options_.tile_width;
  const int tile_h = std::max(1, static_cast<int>(std::lround(static_cast<double>(tile_w) * crop_h / crop_w)));
  const int columns = std::min(options_.columns, static_cast<int>(tiles_.size()));
  const int rows = (static_cast<int>(tiles_.size()) + columns - 1) / columns;
  if (static_cast<long>(rows) * tile_h > kMaxSheetHeight || static_cast<long>(columns) * tile_w > kMaxSheetHeight)
    throw Error(path_.string() + ": a contact sheet of " + std::to_string(columns * tile_w) + "x" +
                std::to_string(static_cast<long>(rows) * tile_h) + " pixels is larger than " +
                std::to_string(kMaxSheetHeight) + " a side; raise contact_sheet_every or lower contact_sheet_tile_width");

  OIIO::ImageBuf sheet(OIIO::ImageSpec(columns * tile_w, rows * tile_h, 3, OIIO::TypeDesc::UINT8));
  OIIO::ImageBufAlgo::zero(sheet);
  for (std::size_t t = 0; t < tiles_.size(); ++t) {
    OIIO::ImageBuf full(OIIO::ImageSpec(width_, height_, 3, OIIO::TypeDesc::UINT8), tiles_[t].data());
    const OIIO::ImageBuf cropped = OIIO::ImageBufAlgo::cut(full, OIIO::ROI(x0, x1 + 1, y0, y1 + 1));
    const int col = static_cast<int>(t) % columns, row = static_cast<int>(t) / columns;
    const OIIO::ImageBuf tile = OIIO::ImageBufAlgo::resize(cropped, "", 0.0f, OIIO::ROI(0, tile_w, 0, tile_h));
    if (tile.has_error() || !OIIO::ImageBufAlgo::paste(sheet, col * tile_w, row * tile_h, 0, 0, tile))
      throw Error(path_.string() + ": could not lay out the contact sheet: " + tile.geterror() + sheet.geterror());
  }
  // PNG by name, whatever the temporary file's suffix.
  if (!path_.parent_path().empty()) std::filesystem::create_directories(path_.parent_path());
  AtomicFile file(path_);
  auto out = OIIO::ImageOutput::create("png");
  if (!out || !out->open(file.temp_path().string(), sheet.spec()) ||
      !out->write_image(OIIO::TypeDesc::UINT8, sheet.localpixels()) || !out->close())
    throw Error(path_.string() + ": could not write the contact sheet: " + (out ? out->geterror() : OIIO::geterror()));
  file.commit();
}

}  // namespace speechface::render

// The contact sheet of a render, made from the frames it already has: every Nth frame's
// beauty in 8-bit sRGB, cropped to the box the head covers over those frames (the union of
// their object ids, or of their alpha without an id AOV, with a margin) so the face is at a
// useful scale, scaled to one tile width and laid out in rows. Written as a PNG to a temporary name and renamed when complete.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "render/exr.h"

namespace speechface::render {

struct ContactSheetOptions {
  int every = 10;        // frames 0, N, 2N ... of the job
  int columns = 5;
  int tile_width = 320;  // pixels; the height follows the crop's aspect
};

class ContactSheet {
 public:
  // `red`: the name of the frames' red channel (green, blue and alpha named alike);
  // `coverage`: a channel that is above 0 where the head is (the id AOV; empty: alpha).
  ContactSheet(std::filesystem::path path, int width, int height, const ContactSheetOptions& options,
               const std::string& red = "R", const std::string& coverage = "");

  // The job's next frame, in order; kept when it falls on the sheet.
  void add(const Image& frame);
  // Writes the PNG; throws Error naming the file when it cannot (and leaves nothing).
  void finish();

 private:
  std::filesystem::path path_;
  int width_, height_;
  ContactSheetOptions options_;
  std::string red_, coverage_;
  int seen_ = 0;
  // Kept frames as 8-bit sRGB RGB, and the box their alpha covers so far.
  std::vector<std::vector<unsigned char>> tiles_;
  int x0_, y0_, x1_ = -1, y1_ = -1;
};

}  // namespace speechface::render

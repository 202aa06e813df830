// The sRGB preview of a render, encoded while it renders: each frame's beauty becomes 8-bit
// sRGB and goes down a pipe to ffmpeg (H.264, with the scene's audio when it has some), so
// a job leaves a playable movie without a process per frame. Written to a hidden temporary
// name and renamed when ffmpeg has finished, like every output.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "core/atomic_file.h"
#include "core/subprocess.h"
#include "render/exr.h"

namespace speechface::render {

class PreviewWriter {
 public:
  // `audio`: a sound file to mux (empty: none); `red`: the name of the frames' red channel
  // ("R", "ViewLayer.Combined.R"), green and blue beside it. Throws Error when ffmpeg
  // cannot start.
  PreviewWriter(const std::filesystem::path& path, int width, int height, double fps,
                const std::filesystem::path& audio, const std::string& red = "R");

  // Appends a frame (its red, green and blue: linear, premultiplied; black behind).
  void add(const Image& frame);
  // Ends the movie; throws Error (and leaves nothing) when ffmpeg failed.
  void finish();

 private:
  std::filesystem::path path_;
  int width_, height_;
  std::string red_;
  AtomicFile file_;
  std::unique_ptr<PipeToProgram> ffmpeg_;
  std::vector<unsigned char> rgb_;
};

// Linear [0, 1] -> 8-bit sRGB (IEC 61966-2-1), clamped.
unsigned char srgb8(float linear);
// srgb8 of what a half channel of the frame's EXR stores of `linear`: the preview and the
// contact sheet show the frames as written, so a rendered frame and the same frame read back
// by a resumed job give the same 8-bit value. From a table over the 65536 halves (a pow per
// value of every pixel was 6 % of a render job's CPU). NaN gives 0.
unsigned char stored_srgb8(float linear);

// The beauty's channel named as `red` is with `letter` (G, B, A) for its last letter:
// "R" -> "G", "ViewLayer.Combined.R" -> "ViewLayer.Combined.G".
std::string beauty_channel(const std::string& red, char letter);

}  // namespace speechface::render

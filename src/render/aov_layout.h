// Which AOV groups a frame carries, their channel names, and where each group starts in
// a pixel's interleaved floats. The shading pass writes straight into this layout, so a
// frame is read back with one copy and never repacked.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace speechface::render {

// The scene file's AOV names: beauty (R G B A), Z, N (N.X N.Y N.Z), albedo
// (albedo.R/G/B), id, cryptomatte (CryptoObject00..02 and CryptoMaterial00..02, .R/.G/.B/.A
// each: 6 ranks of id + coverage per layer), motion (motion.X motion.Y, pixels).
enum class Aov { beauty, depth, normal, albedo, id, cryptomatte, motion };
inline constexpr size_t kAovCount = 7;
inline constexpr int kCryptomatteRanks = 6;
inline constexpr const char* kCryptoObject = "CryptoObject";
inline constexpr const char* kCryptoMaterial = "CryptoMaterial";

const std::vector<std::string>& aov_names();  // in Aov order
const std::vector<std::string>& default_aovs();  // beauty Z N albedo id

struct AovLayout {
  std::vector<std::string> channels;  // in the order the scene listed the groups
  std::array<int, kAovCount> offset;  // first float of each group in a pixel; -1 absent
  std::array<int, kAovCount> count{};  // floats of each group (0 absent)
  int floats_per_pixel = 0;
  bool has(Aov a) const { return offset[static_cast<size_t>(a)] >= 0; }
};

// Throws Error naming the AOV and the valid names for an unknown or repeated one.
AovLayout aov_layout(const std::vector<std::string>& aovs);

// A channel's name in the style a scene asks for ([output] channel_names): "speechface"
// (the names above) or "blender" (Blender's multilayer EXR: ViewLayer.Combined.R,
// ViewLayer.Depth.Z, ViewLayer.Normal.X, ViewLayer.DiffCol.R, ViewLayer.IndexOB.X,
// ViewLayer.Vector.X/Y, ViewLayer.CryptoObject00.R ...).
std::string channel_name(const std::string& channel, const std::string& style);

}  // namespace speechface::render

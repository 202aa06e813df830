#include "render/aov_layout.h"

#include <algorithm>

#include "core/error.h"

namespace speechface::render {

namespace {
std::vector<std::string> channels_of(Aov aov) {
  switch (aov) {
    case Aov::beauty: return {"R", "G", "B", "A"};
    case Aov::depth: return {"Z"};
    case Aov::normal: return {"N.X", "N.Y", "N.Z"};
    case Aov::albedo: return {"albedo.R", "albedo.G", "albedo.B"};
    case Aov::id: return {"id"};
    case Aov::cryptomatte: {
      std::vector<std::string> out;
      for (const char* layer : {kCryptoObject, kCryptoMaterial})
        for (int rank_pair = 0; rank_pair < kCryptomatteRanks / 2; ++rank_pair)
          for (const char* c : {"R", "G", "B", "A"})
            out.push_back(std::string(layer) + (rank_pair < 10 ? "0" : "") + std::to_string(rank_pair) + "." + c);
      return out;
    }
    case Aov::motion: return {"motion.X", "motion.Y"};
  }
  return {};
}
}  // namespace

const std::vector<std::string>& aov_names() {
  static const std::vector<std::string> names = {"beauty", "Z", "N", "albedo", "id", "cryptomatte", "motion"};
  return names;
}

const std::vector<std::string>& default_aovs() {
  static const std::vector<std::string> names = {"beauty", "Z", "N", "albedo", "id"};
  return names;
}

AovLayout aov_layout(const std::vector<std::string>& aovs) {
  AovLayout layout;
  layout.offset.fill(-1);
  const std::vector<std::string>& names = aov_names();
  for (const std::string& aov : aovs) {
    auto it = std::find(names.begin(), names.end(), aov);
    if (it == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw Error("unknown AOV '" + aov + "' (" + list + ")");
    }
    const size_t index = static_cast<size_t>(it - names.begin());
    if (layout.offset[index] >= 0) throw Error("AOV '" + aov + "' is listed twice");
    layout.offset[index] = layout.floats_per_pixel;
    for (std::string& c : channels_of(static_cast<Aov>(index))) layout.channels.push_back(std::move(c));
    layout.count[index] = static_cast<int>(layout.channels.size()) - layout.floats_per_pixel;
    layout.floats_per_pixel = static_cast<int>(layout.channels.size());
  }
  if (aovs.empty()) throw Error("no AOVs requested: a frame needs at least one (e.g. beauty)");
  return layout;
}

std::string channel_name(const std::string& channel, const std::string& style) {
  if (style == "speechface") return channel;
  if (style != "blender") throw Error("unknown channel naming '" + style + "' (speechface, blender)");
  static const std::vector<std::pair<std::string, std::string>> passes = {
      {"N.", "Normal."}, {"albedo.", "DiffCol."}, {"motion.", "Vector."}};
  const std::string layer = "ViewLayer.";
  if (channel == "R" || channel == "G" || channel == "B" || channel == "A") return layer + "Combined." + channel;
  if (channel == "Z") return layer + "Depth.Z";
  if (channel == "id") return layer + "IndexOB.X";
  for (const auto& [ours, theirs] : passes)
    if (channel.rfind(ours, 0) == 0) return layer + theirs + channel.substr(ours.size());
  return layer + channel;  // CryptoObject00.R ...: Blender's names are ours within the layer
}

}  // namespace speechface::render

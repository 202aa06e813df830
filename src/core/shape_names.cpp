#include "core/shape_names.h"

#include <algorithm>
#include <cctype>

namespace speechface {

const std::vector<std::string>& arkit_shape_names() {
  static const std::vector<std::string> names = {
      "eyeBlinkLeft",     "eyeLookDownLeft",  "eyeLookInLeft",     "eyeLookOutLeft",     "eyeLookUpLeft",
      "eyeSquintLeft",    "eyeWideLeft",      "eyeBlinkRight",     "eyeLookDownRight",   "eyeLookInRight",
      "eyeLookOutRight",  "eyeLookUpRight",   "eyeSquintRight",    "eyeWideRight",       "jawForward",
      "jawLeft",          "jawRight",         "jawOpen",           "mouthClose",         "mouthFunnel",
      "mouthPucker",      "mouthLeft",        "mouthRight",        "mouthSmileLeft",     "mouthSmileRight",
      "mouthFrownLeft",   "mouthFrownRight",  "mouthDimpleLeft",   "mouthDimpleRight",   "mouthStretchLeft",
      "mouthStretchRight", "mouthRollLower",  "mouthRollUpper",    "mouthShrugLower",    "mouthShrugUpper",
      "mouthPressLeft",   "mouthPressRight",  "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
      "mouthUpperUpRight", "browDownLeft",    "browDownRight",     "browInnerUp",        "browOuterUpLeft",
      "browOuterUpRight", "cheekPuff",        "cheekSquintLeft",   "cheekSquintRight",   "noseSneerLeft",
      "noseSneerRight",   "tongueOut"};
  return names;
}

const std::vector<std::string>& oculus_viseme_names() {
  static const std::vector<std::string> names = {"viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD",
                                                 "viseme_kk",  "viseme_CH", "viseme_SS", "viseme_nn", "viseme_RR",
                                                 "viseme_aa",  "viseme_E",  "viseme_I",  "viseme_O",  "viseme_U"};
  return names;
}

const std::vector<std::string>& named_shape_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = arkit_shape_names();
    n.insert(n.end(), oculus_viseme_names().begin(), oculus_viseme_names().end());
    return n;
  }();
  return names;
}

int named_shape_index(std::string_view canonical) {
  const std::vector<std::string>& names = named_shape_names();
  const auto it = std::find(names.begin(), names.end(), canonical);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::optional<std::string> canonical_shape_name(std::string_view rig_name) {
  const size_t cut = rig_name.find_last_of(".|");
  if (cut != std::string_view::npos) rig_name.remove_prefix(cut + 1);
  std::string key = lower(rig_name);
  if (ends_with(key, "_l")) key.replace(key.size() - 2, 2, "left");
  else if (ends_with(key, "_r")) key.replace(key.size() - 2, 2, "right");
  for (const auto* set : {&arkit_shape_names(), &oculus_viseme_names()})
    for (const std::string& name : *set)
      if (lower(name) == key) return name;
  return std::nullopt;
}

std::optional<std::string> mirrored_shape_name(const std::string& arkit_name) {
  for (const auto& [from, to] : {std::pair<std::string_view, std::string_view>{"Left", "Right"}, {"Right", "Left"}})
    if (ends_with(arkit_name, from)) return arkit_name.substr(0, arkit_name.size() - from.size()) + std::string(to);
  return std::nullopt;
}

}  // namespace speechface

// What kind of head part an object (a mesh group) is, by its name: the one rule the
// materials (scene/materials.h), the renderer's cut-out cards, the exporter and the rig
// builder's refinement levels all use. In core/ because rig/ needs it and must not depend on
// scene/.
#pragma once
#include <string>
#include <string_view>

namespace speechface {

// "skin", "teeth", "gums", "tongue", "palate", "hair" (brows, lashes, hair: cards cut out by
// their texture's alpha) or "eyes".
inline std::string object_kind(std::string_view name) {
  auto has = [&](const char* s) { return name.find(s) != std::string_view::npos; };
  if (has("teeth") || has("tooth")) return "teeth";
  if (has("gum")) return "gums";
  if (has("tongue")) return "tongue";
  if (has("palate") || has("mouth") || has("cavity")) return "palate";
  // Before "eye": eyebrows and eyelashes are hair.
  if (has("brow") || has("lash") || has("hair")) return "hair";
  if (has("eye")) return "eyes";
  return "skin";
}

}  // namespace speechface

#include "scene/materials.h"

#include <map>

namespace speechface::scene {

std::string material_key(const std::string& object_name) {
  auto has = [&](const char* s) { return object_name.find(s) != std::string::npos; };
  if (has("teeth") || has("tooth")) return "teeth";
  if (has("tongue")) return "tongue";
  if (has("palate") || has("gum") || has("mouth") || has("cavity")) return "palate";
  if (has("eye")) return "eyes";
  return "skin";
}

std::vector<Material> materials_for(std::span<const std::string> objects, const HeadSettings& settings) {
  static const std::map<std::string, Material> defaults = [] {
    std::map<std::string, Material> d;
    Material skin;
    skin.base_colour = {0.62f, 0.43f, 0.34f};
    skin.roughness = 0.5f;
    skin.specular = 0.028f;  // skin's index of refraction ~1.4
    skin.subsurface = 0.55f;
    skin.wrap = 0.35f;
    d["skin"] = skin;
    Material teeth;
    teeth.base_colour = {0.80f, 0.76f, 0.66f};
    teeth.roughness = 0.25f;
    teeth.specular = 0.05f;
    d["teeth"] = teeth;
    Material tongue;
    tongue.base_colour = {0.55f, 0.20f, 0.20f};
    tongue.roughness = 0.35f;
    tongue.subsurface = 0.5f;
    tongue.wrap = 0.3f;
    d["tongue"] = tongue;
    Material palate = tongue;
    palate.base_colour = {0.45f, 0.15f, 0.15f};
    d["palate"] = palate;
    Material eyes;
    eyes.eye = true;
    eyes.roughness = 0.08f;
    eyes.specular = 0.025f;
    d["eyes"] = eyes;
    return d;
  }();
  std::vector<Material> out;
  for (const std::string& object : objects) {
    const std::string key = material_key(object);
    auto it = settings.materials.find(object);  // an exact object name wins over its kind
    if (it == settings.materials.end()) it = settings.materials.find(key);
    out.push_back(it != settings.materials.end() ? it->second : defaults.at(key));
  }
  return out;
}

}  // namespace speechface::scene

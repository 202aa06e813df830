#include "scene/materials.h"

#include <map>

#include "core/object_kind.h"

namespace speechface::scene {

std::string material_key(const std::string& object_name) { return object_kind(object_name); }

std::map<std::string, glm::vec3> textured_object_colours(std::span<const std::string> textured_objects) {
  std::map<std::string, glm::vec3> colours;
  for (const std::string& object : textured_objects) colours[object] = glm::vec3(1.0f);
  return colours;
}

std::vector<Material> materials_for(std::span<const std::string> objects, const HeadSettings& settings,
                                    const std::map<std::string, glm::vec3>& file_colours) {
  static const std::map<std::string, Material> defaults = [] {
    std::map<std::string, Material> d;
    Material skin;
    skin.base_colour = {0.62f, 0.43f, 0.34f};
    skin.roughness = 0.5f;
    skin.specular = 0.028f;  // skin's index of refraction ~1.4
    skin.subsurface = 0.55f;
    skin.wrap = 0.35f;
    // The vermilion: redder and darker than the skin around it (its thin epithelium shows
    // the blood beneath), where the rig's lip region says.
    skin.lip_colour = {0.55f, 0.27f, 0.25f};
    d["skin"] = skin;
    // Enamel: off-white, a rough dielectric (F0 of n ~ 1.6 is 0.05; saliva-wet but not a
    // mirror), translucent enough that light scatters into the parts the lips shadow.
    // Chosen on make demo's frames (tools/bench/look_stats): the GGX lobe at roughness 0.25
    // put the 99th percentile at 7.6x the median (chrome); this gives 3.3x and a median
    // half the skin's, with the cavity occlusion below.
    // Issue 32: with the textured skin (brighter than the old flat colour) the teeth's median
    // fell to 0.56 of the skin's on make demo's open vowels (tests/e2e/look_test.cpp); enamel
    // white and less occlusion of the deep molars bring it back above 0.6. When the shadow
    // map stopped leaving acne on the lit skin (2026-12-24: it had taken 4 % of the skin's
    // light), the ratio fell from 0.61 to 0.59 with the teeth unchanged; the cavity's depth
    // 150 -> 200 mm gives the teeth back what the skin gained (0.61).
    Material teeth;
    teeth.base_colour = {0.90f, 0.87f, 0.80f};
    teeth.roughness = 0.6f;
    teeth.specular = 0.035f;
    teeth.subsurface = 0.8f;
    teeth.wrap = 0.6f;
    teeth.subsurface_tint = {1.0f, 0.9f, 0.8f};
    teeth.cavity_depth = 200.0f;  // incisors (9 mm behind the lips) keep 96 % of the light, molars (45 mm) 80 %
    d["teeth"] = teeth;
    Material gums;  // attached gingiva: pink, moist, a little translucent
    gums.base_colour = {0.62f, 0.27f, 0.27f};
    gums.roughness = 0.35f;
    gums.specular = 0.03f;
    gums.subsurface = 0.5f;
    gums.wrap = 0.3f;
    gums.cavity_depth = 30.0f;
    d["gums"] = gums;
    Material tongue;
    tongue.base_colour = {0.55f, 0.20f, 0.20f};
    tongue.roughness = 0.35f;
    tongue.subsurface = 0.5f;
    tongue.wrap = 0.3f;
    tongue.cavity_depth = 30.0f;  // its tip (19 mm back) at half the light, the root in the dark
    d["tongue"] = tongue;
    Material palate = tongue;
    palate.base_colour = {0.45f, 0.15f, 0.15f};
    d["palate"] = palate;
    // Brows, lashes, hair: cards whose texture's alpha cuts out the strands (the renderer
    // draws nothing where it is below one half). Keratin is a rough dielectric; thin
    // strands let light through, hence the wrap. White: the texture is the colour.
    Material hair;
    hair.base_colour = {1.0f, 1.0f, 1.0f};
    hair.roughness = 0.55f;
    hair.specular = 0.046f;  // keratin, n ~ 1.55
    hair.wrap = 0.5f;
    d["hair"] = hair;
    Material eyes;
    eyes.eye = true;
    eyes.roughness = 0.08f;
    eyes.specular = 0.025f;
    d["eyes"] = eyes;
    return d;
  }();
  std::vector<Material> out;
  for (const std::string& object : objects) {
    if (object == "hair" && !settings.hair) {  // shown only when the scene asks
      out.push_back(defaults.at("hair"));
      out.back().hidden = true;
      continue;
    }
    const std::string key = material_key(object);
    auto it = settings.materials.find(object);  // an exact object name wins over its kind
    if (it == settings.materials.end()) it = settings.materials.find(key);
    if (it != settings.materials.end()) {
      out.push_back(it->second);
      continue;
    }
    out.push_back(defaults.at(key));
    // A file's colour (a character's material, a rig's texture) is the whole look of the
    // object, lips included: the default's lip tint would colour them twice.
    if (const auto c = file_colours.find(object); c != file_colours.end()) {
      out.back().base_colour = c->second;
      out.back().lip_colour = glm::vec3(-1.0f);
    }
  }
  return out;
}

}  // namespace speechface::scene

// Materials per object of a head: the built-in defaults by object kind (skin, teeth,
// tongue, palate, eyes) and the scene's [head.materials.*] overriding them, by exact
// object name first, then by kind. The renderer and the glTF exporter read them here.
#pragma once
#include <map>
#include <span>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace speechface::scene {

// "skin", "teeth", "gums", "tongue", "palate", "hair" (brows, lashes: cut out by their
// texture's alpha) or "eyes" for an object (group) name: core/object_kind.h's rule.
std::string material_key(const std::string& object_name);

// The file colours of objects a texture colours: white, so the texture carries the colour
// (a scene's material still replaces it, and multiplies the texture). The renderer and the
// glTF exporter pass these to materials_for for a rig's textured objects.
std::map<std::string, glm::vec3> textured_object_colours(std::span<const std::string> textured_objects);

// One material per object name, in order. `file_colours`: base colours a character file
// gives its objects (character/): they replace the default's colour, never the scene's.
std::vector<Material> materials_for(std::span<const std::string> objects, const HeadSettings& settings,
                                    const std::map<std::string, glm::vec3>& file_colours = {});

}  // namespace speechface::scene

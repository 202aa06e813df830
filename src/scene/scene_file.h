// The scene file (TOML, docs/scene-format.md). Every error names file:line:column and
// the key; unknown keys are errors with a "did you mean" when one is close.
#pragma once
#include <filesystem>
#include <string_view>

#include "scene/scene.h"

namespace speechface::scene {

Scene load_scene(const std::filesystem::path& path);
// The same from text already in memory (`path` is only used in messages and to
// resolve relative paths).
Scene parse_scene(std::string_view text, const std::filesystem::path& path);

}  // namespace speechface::scene

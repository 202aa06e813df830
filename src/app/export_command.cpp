// `speechface export gltf --rig RIG --anim ANIM --out FILE.glb [--level N]`: the head and
// its animation for other tools (Blender, three.js), docs/export-format.md.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "export/gltf_export.h"
#include "scene/scene.h"

namespace speechface::app {

void add_export_command(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("export", "Export a head and its animation for other tools");
  cmd->require_subcommand(1);
  struct GltfArgs {
    std::filesystem::path rig, anim, out;
    int level = scene::RenderSettings{}.subdivision_level;  // a scene's default
  };
  auto a = std::make_shared<GltfArgs>();
  CLI::App* gltf = cmd->add_subcommand("gltf", "Binary glTF 2.0 (.glb): refined head, morph targets, jaw and eye joints, animation");
  gltf->add_option("--rig", a->rig, "Rig folder, its rig.json, or an OBJ mesh")->required();
  gltf->add_option("--anim", a->anim, "Animation file (JSON or CSV, docs/animation-format.md)")->required();
  gltf->add_option("--out", a->out, "Output .glb file")->required();
  gltf->add_option("--level", a->level, "Subdivision level, as a scene's [render] subdivision")
      ->check(CLI::Range(0, 4))->capture_default_str();
  gltf->callback([a] {
    const auto start = std::chrono::steady_clock::now();
    const exporter::GltfStats s = exporter::export_gltf(a->rig, a->anim, a->out, a->level);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s: %zu bytes, %d primitives, %zu vertices, %zu triangles, %d morph targets, %d frames (%.2f s)\n",
                a->out.c_str(), s.bytes, s.primitives, s.vertices, s.triangles, s.targets, s.frames, seconds);
  });
}

}  // namespace speechface::app

// `speechface head make --out DIR`: the default head (head.obj + binding.toml): the MakeHuman
// CC0 head imported from ../shared/data/makehuman (the default style), or the procedural one.
// Option parsing and printing around rig/rig_folder.h.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "rig/rig_folder.h"

namespace speechface::app {

void add_head_command(CLI::App& root) {
  CLI::App* head = root.add_subcommand("head", "The default head");
  head->require_subcommand(1);
  auto opts = std::make_shared<rig::DefaultHeadOptions>();
  CLI::App* make = head->add_subcommand(
      "make", "Make the default head: OBJ control cage with groups + marker binding (docs/head-model.md)");
  make->add_option("--out", opts->out, "Output folder (gets head.obj and binding.toml)")->capture_default_str();
  make->add_option("--style", opts->style, "makehuman: MakeHuman's CC0 head (what assets/head ships); procedural: generated")
      ->check(CLI::IsMember({"makehuman", "procedural"}))->capture_default_str();
  make->add_option("--source", opts->source, "makehuman: the MakeHuman data folder (base.obj)")->capture_default_str();
  make->add_option("--binding", opts->binding, "makehuman: marker binding of base.obj")->capture_default_str();
  make->add_option("--arkit", opts->arkit, "makehuman: ARKit / Oculus .target files on base.obj (\"\": none)")
      ->capture_default_str();
  make->add_option("--meridians", opts->meridians, "procedural: vertices around each ring about the mouth (multiple of 4)")
      ->check(CLI::Range(16, 512))->capture_default_str();
  make->callback([opts] {
    const rig::GeneratedHead made = rig::make_default_head(*opts);
    std::printf("%s: %d vertices, %d faces, %zu groups\n%s: %zu markers\n", (opts->out / "head.obj").c_str(),
                made.mesh.vertex_count(), made.mesh.face_count(), made.mesh.groups.size(),
                (opts->out / "binding.toml").c_str(), made.markers.size());
  });
}

}  // namespace speechface::app

// `speechface head make --out DIR`: generates the default head (head.obj + binding.toml).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "rig/head_generator.h"

namespace speechface::app {

void add_head_command(CLI::App& root) {
  CLI::App* head = root.add_subcommand("head", "The procedural default head");
  head->require_subcommand(1);
  struct Options {
    std::filesystem::path out = "assets/head";
    int meridians = rig::HeadOptions{}.meridians;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* make = head->add_subcommand(
      "make", "Generate the default head: OBJ control cage with groups + marker binding (docs/head-model.md)");
  make->add_option("--out", opts->out, "Output folder (gets head.obj and binding.toml)")->capture_default_str();
  make->add_option("--meridians", opts->meridians, "Vertices around each ring about the mouth (multiple of 4)")
      ->check(CLI::Range(16, 512))
      ->capture_default_str();
  make->callback([opts] {
    rig::HeadOptions options;
    options.meridians = opts->meridians;
    const rig::GeneratedHead generated = rig::generate_head(options);
    rig::write_head(generated, opts->out);
    std::printf("%s: %d vertices, %d faces, %zu groups\n%s: %zu markers\n", (opts->out / "head.obj").c_str(),
                generated.mesh.vertex_count(), generated.mesh.face_count(), generated.mesh.groups.size(),
                (opts->out / "binding.toml").c_str(), generated.markers.size());
  });
}

}  // namespace speechface::app

// `speechface head make --out DIR`: the default head (head.obj + binding.toml): the MakeHuman
// CC0 head imported from ../shared/data/makehuman (the default style), or the procedural one.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "rig/head_generator.h"
#include "rig/makehuman_head.h"

namespace speechface::app {

void add_head_command(CLI::App& root) {
  CLI::App* head = root.add_subcommand("head", "The default head");
  head->require_subcommand(1);
  struct Options {
    std::filesystem::path out = "assets/head";
    std::string style = "makehuman";
    std::filesystem::path source = "../shared/data/makehuman";
    std::filesystem::path binding = "assets/makehuman/binding.toml";
    std::filesystem::path arkit = "../shared/data/arkit/hm08-targets";
    int meridians = rig::HeadOptions{}.meridians;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* make = head->add_subcommand(
      "make", "Make the default head: OBJ control cage with groups + marker binding (docs/head-model.md)");
  make->add_option("--out", opts->out, "Output folder (gets head.obj and binding.toml)")->capture_default_str();
  make->add_option("--style", opts->style, "makehuman: MakeHuman's CC0 head (what assets/head ships); procedural: generated")
      ->check(CLI::IsMember({"makehuman", "procedural"}))
      ->capture_default_str();
  make->add_option("--source", opts->source, "makehuman: the MakeHuman data folder (base.obj)")->capture_default_str();
  make->add_option("--binding", opts->binding, "makehuman: marker binding of base.obj")->capture_default_str();
  make->add_option("--arkit", opts->arkit, "makehuman: ARKit / Oculus .target files on base.obj (\"\": none)")
      ->capture_default_str();
  make->add_option("--meridians", opts->meridians, "procedural: vertices around each ring about the mouth (multiple of 4)")
      ->check(CLI::Range(16, 512))
      ->capture_default_str();
  make->callback([opts] {
    rig::GeneratedHead made;
    if (opts->style == "procedural") {
      rig::HeadOptions options;
      options.meridians = opts->meridians;
      made = rig::generate_head(options);
      rig::write_head(made, opts->out);
    } else {
      if (!std::filesystem::is_directory(opts->source))
        throw Error(opts->source.string() + ": not a folder (--source: MakeHuman's data, ../shared/data/makehuman)");
      made = rig::import_makehuman_head(opts->source, opts->binding, opts->arkit);
      rig::write_makehuman_head(made, opts->binding, opts->out);
      if (!made.arkit_shapes.empty()) {
        // The targets' MIT licence travels with the shapes made from them.
        const std::filesystem::path licence = opts->arkit / "LICENSE";
        write_file_atomic(opts->out / "arkit-LICENSE", read_file(licence, "the ARKit targets' licence"));
      }
    }
    std::printf("%s: %d vertices, %d faces, %zu groups\n%s: %zu markers\n", (opts->out / "head.obj").c_str(),
                made.mesh.vertex_count(), made.mesh.face_count(), made.mesh.groups.size(),
                (opts->out / "binding.toml").c_str(), made.markers.size());
  });
}

}  // namespace speechface::app

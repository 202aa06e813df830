// `speechface rig build` (difference shapes and jaw from a face model on a bound mesh)
// and `speechface rig info`: option parsing and printing around rig/rig_folder.h.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "head/rig_file.h"
#include "rig/rig_folder.h"

namespace speechface::app {

namespace {

void build(const rig::RigFolderOptions& o) {
  const rig::RigFolder made = rig::build_rig_folder(o);
  const head::Rig& rig = made.rig;
  const rig::RigBuildReport& report = made.report;
  std::printf("rig: %s\n  %d components, %d skin vertices moved, model->mesh scale %.4f (alignment rms %.2f)\n",
              (o.out / "rig.json").c_str(), rig.components, report.moved_vertices, report.scale, report.alignment_rms);
  for (const head::Shape& s : rig.shapes) std::printf("  shape %s: %zu vertices\n", s.name.c_str(), s.vertices.size());
  for (size_t q = 0; q < report.jaw_degrees.size(); ++q)
    std::printf("  PCA%zu: [%.2f, %.2f], jaw %.2f deg at max\n", q + 1, rig.weight_min[q], rig.weight_max[q],
                report.jaw_degrees[q]);
}
}  // namespace

void add_rig_command(CLI::App& root) {
  CLI::App* rig = root.add_subcommand("rig", "Rigs: difference face shapes and the jaw on a head mesh");
  rig->require_subcommand(1);
  auto o = std::make_shared<rig::RigFolderOptions>();
  CLI::App* b = rig->add_subcommand("build", "Build PCA'q+/- shapes and the jaw from a face model (docs/rig-format.md)");
  b->add_option("--mesh", o->mesh, "Head mesh (OBJ with groups: skin, teeth_lower, tongue, ...)")->required()->check(CLI::ExistingFile);
  b->add_option("--binding", o->binding, "Marker binding (TOML, docs/head-model.md)")->required()->check(CLI::ExistingFile);
  b->add_option("--model", o->model, "Model folder with face.json")->required();
  b->add_option("--out", o->out, "Rig folder to write (rig.json + cage.obj)")->required();
  b->add_option("--shapes", o->shapes, "Named shapes of the mesh (shapes.json; default: the one beside --mesh, if any)")
      ->check(CLI::ExistingFile);
  b->add_option("--texture", o->textures, "GROUP=IMAGE: a group's base-colour texture (copied into the rig), repeatable");
  b->add_option("--sigma", o->rig.cluster_sigma, "Cluster fall-off along the surface (mesh units)")->capture_default_str();
  b->add_option("--lip-smoothing", o->rig.lip_smoothing_passes, "Smoothing passes over the lips")->capture_default_str();
  b->callback([o] { build(*o); });
  auto path = std::make_shared<std::filesystem::path>();
  CLI::App* i = rig->add_subcommand("info", "Components, ranges, jaw axis and vertex counts of a rig");
  i->add_option("rig", *path, "Rig folder or rig.json")->required();
  i->callback([path] { std::printf("%s", rig::summarize_rig(*path).c_str()); });
}

}  // namespace speechface::app

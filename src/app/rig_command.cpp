// `speechface rig build` (difference shapes and jaw from a face model on a bound mesh)
// and `speechface rig info`.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "head/followers.h"
#include "face/model_file.h"
#include "rig/binding.h"
#include "rig/rig_builder.h"
#include "head/rig_file.h"

namespace speechface::app {

namespace {
namespace fs = std::filesystem;

struct BuildOptions {
  fs::path mesh, binding, model, out, shapes;
  std::vector<std::string> textures;  // GROUP=FILE
  rig::RigBuildOptions rig;
};

fs::path rig_json(const fs::path& p) { return fs::is_directory(p) ? p / "rig.json" : p; }

void build(const BuildOptions& o) {
  const head::Mesh mesh = head::read_obj(o.mesh);
  std::vector<rig::BoundMarker> markers;
  for (const rig::MarkerBinding& b : rig::read_binding(o.binding, mesh)) markers.push_back({b.name, b.position, b.face});
  const face::FaceModelFile model = face::read_face_model(o.model);
  rig::RigBuildReport report;
  rig::RigBuildOptions options = o.rig;
  // The head's followers (brows, lashes) take every difference shape: followers.json beside the mesh.
  if (const fs::path followers = o.mesh.parent_path() / "followers.json"; fs::exists(followers))
    options.followers = head::read_followers(followers, mesh.vertex_count());
  head::Rig rig = rig::build_rig(mesh, markers, model.pca, options, &report);
  // Textures are copied into the rig's folder, which stays self-contained (head/rig_file.h).
  fs::create_directories(o.out);
  for (const std::string& t : o.textures) {
    const size_t eq = t.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == t.size())
      throw Error("--texture " + t + ": expected GROUP=FILE (e.g. skin=skin.png)");
    const std::string group = t.substr(0, eq);
    const fs::path file = t.substr(eq + 1);
    if (mesh.group_index(group) < 0) throw Error("--texture " + t + ": " + o.mesh.string() + " has no group '" + group + "'");
    const std::string name = group + file.extension().string();
    write_file_atomic(o.out / name, read_file(file, "the texture", kMaxImageFileBytes));
    rig.textures[group] = name;
  }
  // The head's named shapes (eyelids) ride along unchanged: shapes.json beside the mesh
  // unless --shapes names another file.
  const fs::path shapes = !o.shapes.empty() ? o.shapes : o.mesh.parent_path() / "shapes.json";
  if (!o.shapes.empty() || fs::exists(shapes)) rig.shapes = head::read_shapes(shapes, mesh.vertex_count());
  head::write_rig(o.out, rig);
  std::printf("rig: %s\n  %d components, %d skin vertices moved, model->mesh scale %.4f (alignment rms %.2f)\n",
              (o.out / "rig.json").c_str(), rig.components, report.moved_vertices, report.scale, report.alignment_rms);
  for (const head::Shape& s : rig.shapes) std::printf("  shape %s: %zu vertices\n", s.name.c_str(), s.vertices.size());
  for (size_t q = 0; q < report.jaw_degrees.size(); ++q)
    std::printf("  PCA%zu: [%.2f, %.2f], jaw %.2f deg at max\n", q + 1, rig.weight_min[q], rig.weight_max[q],
                report.jaw_degrees[q]);
}

void info(const fs::path& path) {
  const head::Rig rig = head::read_rig(rig_json(path));
  std::printf("cage: %d vertices, %d faces, units %s\n", rig.cage.vertex_count(), rig.cage.face_count(),
              rig.units.c_str());
  for (const std::string& g : rig.cage.groups) {
    int faces = 0;
    const int gi = rig.cage.group_index(g);
    for (int f : rig.cage.face_group) faces += f == gi;
    int max_level = 4;
    for (const head::RigPart& p : rig.parts)
      if (p.group == g) max_level = p.max_level;
    const auto texture = rig.textures.find(g);
    std::printf("  %-14s %6d faces, max level %d%s\n", g.c_str(), faces, max_level,
                texture == rig.textures.end() ? "" : (", texture " + texture->second).c_str());
  }
  std::printf("components: %d\n", rig.components);
  for (int q = 0; q < rig.components; ++q) {
    size_t plus = 0, minus = 0;
    for (const head::Target& t : rig.targets)
      if (t.component == q) (t.positive ? plus : minus) += t.vertices.size();
    std::printf("  PCA%d: [%.3f, %.3f], PCA'+ moves %zu vertices, PCA'- %zu, jaw %.3f deg per unit\n", q + 1,
                rig.weight_min[static_cast<size_t>(q)], rig.weight_max[static_cast<size_t>(q)], plus, minus,
                rig.jaw.degrees_per_weight.empty() ? 0.0 : rig.jaw.degrees_per_weight[static_cast<size_t>(q)]);
  }
  std::printf("jaw: pivot (%.2f, %.2f, %.2f), axis (%.3f, %.3f, %.3f), %zu weighted vertices\n", rig.jaw.pivot.x(),
              rig.jaw.pivot.y(), rig.jaw.pivot.z(), rig.jaw.axis.x(), rig.jaw.axis.y(), rig.jaw.axis.z(),
              rig.jaw.vertices.size());
}
}  // namespace

void add_rig_command(CLI::App& root) {
  CLI::App* rig = root.add_subcommand("rig", "Rigs: difference face shapes and the jaw on a head mesh");
  rig->require_subcommand(1);
  auto o = std::make_shared<BuildOptions>();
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
  auto path = std::make_shared<fs::path>();
  CLI::App* i = rig->add_subcommand("info", "Components, ranges, jaw axis and vertex counts of a rig");
  i->add_option("rig", *path, "Rig folder or rig.json")->required();
  i->callback([path] { info(*path); });
}

}  // namespace speechface::app

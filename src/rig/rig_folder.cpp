#include "rig/rig_folder.h"

#include <cstdio>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "face/model_file.h"
#include "head/followers.h"
#include "rig/binding.h"
#include "rig/makehuman_head.h"

namespace speechface::rig {
namespace fs = std::filesystem;

RigFolder build_rig_folder(const RigFolderOptions& o) {
  const head::Mesh mesh = head::read_obj(o.mesh);
  std::vector<BoundMarker> markers;
  for (const MarkerBinding& b : read_binding(o.binding, mesh)) markers.push_back({b.name, b.position, b.face});
  const face::FaceModelFile model = face::read_face_model(o.model);
  RigFolder result;
  RigBuildOptions options = o.rig;
  // The head's followers (brows, lashes) take every difference shape: followers.json beside the mesh.
  if (const fs::path followers = o.mesh.parent_path() / "followers.json"; fs::exists(followers))
    options.followers = head::read_followers(followers, mesh.vertex_count());
  head::Rig& rig = result.rig;
  rig = build_rig(mesh, markers, model.pca, options, &result.report);
  // Textures are copied into the rig's folder, which stays self-contained (head/rig_file.h).
  // One image given to several groups (both eyes) is copied once, under the first one's name.
  fs::create_directories(o.out);
  std::map<fs::path, std::string> copied;
  for (const std::string& t : o.textures) {
    const size_t eq = t.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == t.size())
      throw Error("--texture " + t + ": expected GROUP=FILE (e.g. skin=skin.png)");
    const std::string group = t.substr(0, eq);
    const fs::path file = t.substr(eq + 1);
    if (mesh.group_index(group) < 0) throw Error("--texture " + t + ": " + o.mesh.string() + " has no group '" + group + "'");
    if (const auto same = copied.find(file.lexically_normal()); same != copied.end()) {
      rig.textures[group] = same->second;
      continue;
    }
    const std::string name = group + file.extension().string();
    write_file_atomic(o.out / name, read_file(file, "the texture", kMaxImageFileBytes));
    rig.textures[group] = name;
    copied[file.lexically_normal()] = name;
  }
  // The head's named shapes (eyelids) ride along unchanged: shapes.json beside the mesh
  // unless --shapes names another file.
  const fs::path shapes = !o.shapes.empty() ? o.shapes : o.mesh.parent_path() / "shapes.json";
  if (!o.shapes.empty() || fs::exists(shapes)) rig.shapes = head::read_shapes(shapes, mesh.vertex_count());
  head::write_rig(o.out, rig);
  return result;
}

namespace {
template <class... Args>
void append(std::string& s, const char* format, Args... args) {
  char line[512];
  std::snprintf(line, sizeof line, format, args...);
  s += line;
}
}  // namespace

std::string summarize_rig(const head::Rig& rig) {
  std::string s;
  append(s, "cage: %d vertices, %d faces, units %s\n", rig.cage.vertex_count(), rig.cage.face_count(), rig.units.c_str());
  for (const std::string& g : rig.cage.groups) {
    int faces = 0;
    const int gi = rig.cage.group_index(g);
    for (int f : rig.cage.face_group) faces += f == gi;
    int max_level = 4;
    for (const head::RigPart& p : rig.parts)
      if (p.group == g) max_level = p.max_level;
    const auto texture = rig.textures.find(g);
    append(s, "  %-14s %6d faces, max level %d%s\n", g.c_str(), faces, max_level,
           texture == rig.textures.end() ? "" : (", texture " + texture->second).c_str());
  }
  append(s, "components: %d\n", rig.components);
  for (int q = 0; q < rig.components; ++q) {
    size_t plus = 0, minus = 0;
    for (const head::Target& t : rig.targets)
      if (t.component == q) (t.positive ? plus : minus) += t.vertices.size();
    append(s, "  PCA%d: [%.3f, %.3f], PCA'+ moves %zu vertices, PCA'- %zu, jaw %.3f deg per unit\n", q + 1,
           rig.weight_min[static_cast<size_t>(q)], rig.weight_max[static_cast<size_t>(q)], plus, minus,
           rig.jaw.degrees_per_weight.empty() ? 0.0 : rig.jaw.degrees_per_weight[static_cast<size_t>(q)]);
  }
  append(s, "jaw: pivot (%.2f, %.2f, %.2f), axis (%.3f, %.3f, %.3f), %zu weighted vertices\n", rig.jaw.pivot.x(),
         rig.jaw.pivot.y(), rig.jaw.pivot.z(), rig.jaw.axis.x(), rig.jaw.axis.y(), rig.jaw.axis.z(),
         rig.jaw.vertices.size());
  return s;
}

std::string summarize_rig(const fs::path& rig) {
  return summarize_rig(head::read_rig(fs::is_directory(rig) ? rig / "rig.json" : rig));
}

GeneratedHead make_default_head(const DefaultHeadOptions& o) {
  GeneratedHead made;
  if (o.style == "procedural") {
    HeadOptions options;
    options.meridians = o.meridians;
    made = generate_head(options);
    write_head(made, o.out);
    return made;
  }
  if (o.style != "makehuman") throw Error("head style '" + o.style + "': expected makehuman or procedural");
  if (!fs::is_directory(o.source))
    throw Error(o.source.string() + ": not a folder (--source: MakeHuman's data, ../shared/data/makehuman)");
  made = import_makehuman_head(o.source, o.binding, o.arkit);
  write_makehuman_head(made, o.binding, o.out);
  if (!made.arkit_shapes.empty()) {
    // The targets' MIT licence travels with the shapes made from them.
    write_file_atomic(o.out / "arkit-LICENSE", read_file(o.arkit / "LICENSE", "the ARKit targets' licence"));
  }
  return made;
}

}  // namespace speechface::rig

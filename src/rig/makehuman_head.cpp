#include "rig/makehuman_head.h"

#include <Eigen/Geometry>
#include <fstream>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "rig/binding.h"

namespace speechface::rig {
namespace fs = std::filesystem;

namespace {

constexpr float kMillimetresPerUnit = 100.0f;  // MakeHuman's OBJ units are decimetres

const std::map<std::string, std::string>& part_names() {
  static const std::map<std::string, std::string> names = {
      {"body", "skin"},
      {"helper-l-eye", "eye_left"},
      {"helper-r-eye", "eye_right"},
      {"helper-upper-teeth", "teeth_upper"},
      {"helper-lower-teeth", "teeth_lower"},
      {"helper-tongue", "tongue"}};
  return names;
}

// The "# note" line under each [markers.NAME] of a binding file (what the marker is, anatomically).
std::map<std::string, std::string> marker_notes(const fs::path& binding) {
  std::ifstream in(binding);
  std::map<std::string, std::string> notes;
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.rfind("[markers.", 0) == 0 && line.back() == ']') {
      current = line.substr(9, line.size() - 10);
    } else if (!current.empty() && line.rfind("# ", 0) == 0) {
      notes[current] = line.substr(2);
      current.clear();
    }
  }
  return notes;
}


// MakeHuman's body mesh carries its own mouth bag (the skin folds in at the lips and lines
// the oral cavity). Those faces become group "mouth": a dark, wet inside (scene/materials.h
// maps it to the palate's material) instead of skin lit like a cheek. A face is inside the
// mouth when it lies behind the lips' front, within the cavity's reach, and faces the
// cavity's centre rather than away from the head.
void mark_mouth_interior(head::Mesh& mesh) {
  const Eigen::Vector3f cavity_centre(0.0f, -4.0f, -35.0f);
  const int skin = mesh.group_index("skin");
  const int mouth = static_cast<int>(mesh.groups.size());
  mesh.groups.push_back("mouth");
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (mesh.face_group[static_cast<size_t>(f)] != skin) continue;
    const int n = offsets[f + 1] - offsets[f];
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::Zero();
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(offsets[f] + k)])];
      const Eigen::Vector3f& q =
          mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(offsets[f] + (k + 1) % n)])];
      centroid += p / static_cast<float>(n);
      normal += p.cross(q);  // Newell's method: the outward normal of a counter-clockwise face
    }
    const Eigen::Vector3f to_centre = cavity_centre - centroid;
    const bool within = std::abs(centroid.x()) < 45.0f && centroid.y() > -40.0f && centroid.y() < 30.0f &&
                        centroid.z() < -3.0f && to_centre.norm() < 70.0f;
    if (within && normal.normalized().dot(to_centre.normalized()) > 0.2f) mesh.face_group[static_cast<size_t>(f)] = mouth;
  }
}

// MakeHuman's targets that become the rig's eyelid shapes: each lid's full closure.
const std::pair<const char*, const char*> kLidTargets[] = {{"eye-left-closure.target", "blink_left"},
                                                           {"eye-right-closure.target", "blink_right"}};

// A MakeHuman .target file ("index dx dy dz" lines in base.obj's vertices and units, '#'
// comments) as a shape on the head region's vertices, in mm.
head::Shape read_target(const fs::path& file, const std::string& name, const std::vector<int>& original_vertex) {
  std::map<int, int> region_vertex;
  for (size_t v = 0; v < original_vertex.size(); ++v) region_vertex[original_vertex[v]] = static_cast<int>(v);
  std::istringstream in(read_file(file, "a MakeHuman target"));
  head::Shape shape;
  shape.name = name;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    int index = -1;
    float dx = 0, dy = 0, dz = 0;
    if (!(fields >> index >> dx >> dy >> dz) || index < 0)
      throw Error(FileLoc{file.string(), line_no, 1}, "expected \"vertex dx dy dz\"");
    const auto it = region_vertex.find(index);
    if (it == region_vertex.end()) continue;  // below the neck cut
    shape.vertices.push_back(it->second);
    shape.deltas.emplace_back(dx * kMillimetresPerUnit, dy * kMillimetresPerUnit, dz * kMillimetresPerUnit);
  }
  if (shape.vertices.empty()) fail_in_file(file, "moves no vertex of the head region");
  return shape;
}

}  // namespace

head::Extracted makehuman_head_region(const fs::path& makehuman_dir, float neck_cut_dm) {
  const fs::path obj = makehuman_dir / "base.obj";
  const head::Mesh body = head::read_obj(obj);
  std::vector<std::string> groups;
  for (const auto& [group, name] : part_names()) {
    if (body.group_index(group) < 0) fail_in_file(obj, "no group \"" + group + "\" (is this MakeHuman's hm08 base.obj?)");
    groups.push_back(group);
  }
  head::Extracted head = head::extract_groups(body, groups, [&](const Eigen::Vector3f& p) { return p.y() > neck_cut_dm; });
  for (Eigen::Vector3f& p : head.mesh.positions) p *= kMillimetresPerUnit;
  for (std::string& g : head.mesh.groups) g = part_names().at(g);
  return head;
}

GeneratedHead import_makehuman_head(const fs::path& makehuman_dir, const fs::path& binding) {
  head::Extracted region = makehuman_head_region(makehuman_dir, kDefaultHeadNeckCutDm);
  // The binding is of base.obj in its own units and groups: resolve it on the region in dm.
  head::Mesh in_dm = region.mesh;
  for (Eigen::Vector3f& p : in_dm.positions) p /= kMillimetresPerUnit;
  for (std::string& g : in_dm.groups)
    for (const auto& [group, name] : part_names())
      if (g == name) g = group;
  const std::vector<MarkerBinding> bound = read_binding(binding, in_dm);
  auto position = [&](const std::string& name) {
    for (const MarkerBinding& b : bound)
      if (b.name == name) return Eigen::Vector3f(b.position * kMillimetresPerUnit);
    fail_in_file(binding, "no marker " + name);
  };
  // The origin: the middle of the closed mouth line, between the two midline lip markers,
  // rounded to 0.1 mm so the written mesh does not carry float noise.
  Eigen::Vector3f origin = 0.5f * (position("lip_upper") + position("lip_lower"));
  origin.x() = 0.0f;
  for (int k = 0; k < 3; ++k) origin[k] = std::round(origin[k] * 10.0f) / 10.0f;

  GeneratedHead head;
  for (const auto& [file, name] : kLidTargets)
    head.shapes.push_back(read_target(makehuman_dir / "targets" / file, name, region.original_vertex));
  head.mesh = std::move(region.mesh);
  for (Eigen::Vector3f& p : head.mesh.positions) p -= origin;
  mark_mouth_interior(head.mesh);
  head::validate(head.mesh, "the MakeHuman head");
  const std::map<std::string, std::string> notes = marker_notes(binding);
  const int skin[] = {head.mesh.group_index("skin")};
  for (const MarkerBinding& b : bound) {
    const MarkerBinding snapped = nearest_surface_point(head.mesh, b.position * kMillimetresPerUnit - origin, skin);
    const auto note = notes.find(b.name);
    head.markers.push_back({b.name, snapped.position, note == notes.end() ? "" : note->second});
  }
  return head;
}

void write_makehuman_head(const GeneratedHead& head, const fs::path& binding,
                          const fs::path& folder) {
  write_head(head, folder,
             "Marker binding of the default head (head.obj: MakeHuman hm08, CC0), written by\n"
             "`speechface head make` from " + binding.filename().string() + ". The paper's layout: 14 face markers\n"
             "on the subject's left half (+x), mirrored to the right by symmetry (x -> -x), and 4 head\n"
             "markers on rigid parts. Positions in mm in head.obj's frame (origin: the middle of the\n"
             "closed mouth line), on the skin. Format: docs/head-model.md.");
  std::ostringstream provenance;
  provenance
      << "# The default head: provenance and licence\n\n"
      << "`head.obj` is the head region of the MakeHuman hm08 base mesh (`base.obj` of\n"
      << "`../shared/data/makehuman`, CC0 1.0 Universal, see `LICENSE.ASSETS.md` there and\n"
      << "https://creativecommons.org/publicdomain/zero/1.0/): the body faces above the neck cut\n"
      << "(y > " << kDefaultHeadNeckCutDm << " dm), the eye, teeth and tongue helpers, converted from decimetres to mm and moved\n"
      << "so the origin is the middle of the closed mouth line. `shapes.json` holds the eyelids'\n"
      << "closing shapes, MakeHuman's `targets/eye-left-closure.target` and `eye-right-closure.target`\n"
      << "(CC0, same licence) on those vertices in mm. `binding.toml` is `"
      << binding.filename().string() << "`\n"
      << "(written by tools/makehuman_binding.py from the same mesh) moved with it. Both are made by\n"
      << "`tools/make-default-head` (`speechface head make --source DIR`), `rig/` by `speechface rig\n"
      << "build` from them and assets/model. CC0 needs no attribution; this file says where it came from.\n";
  write_file_atomic(folder / "PROVENANCE.md", provenance.str());
}

}  // namespace speechface::rig

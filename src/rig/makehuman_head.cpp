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
#include "core/shape_names.h"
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

// MakeHuman's targets that become the rig's named shapes: each lid's full closure, each
// brow's full raise.
const std::pair<const char*, const char*> kShapeTargets[] = {{"eye-left-closure.target", "blink_left"},
                                                             {"eye-right-closure.target", "blink_right"},
                                                             {"eyebrows-left-up.target", "brow_raise_left"},
                                                             {"eyebrows-right-up.target", "brow_raise_right"}};

// A MakeHuman target as a shape on the head region's vertices (original_vertex: region ->
// base.obj), in mm.
head::Shape read_target(const fs::path& file, const std::string& name, const std::vector<int>& original_vertex,
                        bool may_be_empty = false) {
  std::map<int, int> region_vertex;
  for (size_t v = 0; v < original_vertex.size(); ++v)
    if (original_vertex[v] >= 0) region_vertex[original_vertex[v]] = static_cast<int>(v);
  head::Shape shape;
  shape.name = name;
  for (const auto& [index, delta] : read_makehuman_target(file)) {
    const auto it = region_vertex.find(index);
    if (it == region_vertex.end()) continue;  // below the neck cut
    shape.vertices.push_back(it->second);
    shape.deltas.push_back(delta);
  }
  if (shape.vertices.empty() && !may_be_empty) fail_in_file(file, "moves no vertex of the head region");
  return shape;
}

// Connected pieces of a mesh (faces sharing vertices), as lists of faces.
std::vector<std::vector<int>> connected_pieces(const head::Mesh& mesh) {
  std::vector<int> parent(static_cast<size_t>(mesh.vertex_count()));
  for (size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  auto root = [&](int v) {
    while (parent[static_cast<size_t>(v)] != v) v = parent[static_cast<size_t>(v)] = parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
    return v;
  };
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int c = offsets[f] + 1; c < offsets[f + 1]; ++c)
      parent[static_cast<size_t>(root(mesh.face_vertices[static_cast<size_t>(c)]))] =
          root(mesh.face_vertices[static_cast<size_t>(offsets[f])]);
  std::map<int, std::vector<int>> by_root;
  for (int f = 0; f < mesh.face_count(); ++f) by_root[root(mesh.face_vertices[static_cast<size_t>(offsets[f])])].push_back(f);
  std::vector<std::vector<int>> pieces;
  for (auto& [r, faces] : by_root) pieces.push_back(std::move(faces));
  return pieces;
}

Eigen::Vector3f face_centroid(const head::Mesh& mesh, const std::vector<int>& offsets, int f) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int k = offsets[f]; k < offsets[f + 1]; ++k) c += mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])];
  return c / static_cast<float>(offsets[f + 1] - offsets[f]);
}

// MakeHuman's modelled teeth (teeth_base.obj: 32 teeth and one piece of gums, in the base
// mesh's units but where it was modelled, about 4 cm below this head's mouth) in place of
// the helper boxes, which Catmull-Clark shrinks into blobs hidden behind the lips (issue 15:
// the upper teeth never showed). Placed by a translation only (same units, same body):
// the upper central incisors' edge and labial face go to `incisor_edge_front`. Split into
// upper and lower by the occlusal plane (the least-squares line through the teeth's
// centres); the gums' faces follow the same plane. Appends groups teeth_upper, teeth_lower, gums_upper,
// gums_lower to `head` (whose helper teeth must be gone).
void add_modelled_teeth(head::Mesh& head, const fs::path& teeth_obj, const Eigen::Vector3f& incisor_edge_front) {
  head::Mesh teeth = head::read_obj(teeth_obj);
  for (Eigen::Vector3f& p : teeth.positions) p *= kMillimetresPerUnit;
  const std::vector<int> offsets = teeth.face_offsets();
  std::vector<std::vector<int>> pieces = connected_pieces(teeth);
  if (pieces.size() < 9) fail_in_file(teeth_obj, "expected the gums and the teeth as separate pieces, found " + std::to_string(pieces.size()));
  std::sort(pieces.begin(), pieces.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  const std::vector<int> gums = pieces.front();
  struct Tooth {
    std::vector<int> faces;
    Eigen::Vector3f centre, lo, hi;
  };
  std::vector<Tooth> tooth;
  for (size_t i = 1; i < pieces.size(); ++i) {
    Tooth t{pieces[i], Eigen::Vector3f::Zero(), Eigen::Vector3f::Constant(1e30f), Eigen::Vector3f::Constant(-1e30f)};
    for (int f : t.faces) {
      t.centre += face_centroid(teeth, offsets, f) / static_cast<float>(t.faces.size());
      for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
        const Eigen::Vector3f& p = teeth.positions[static_cast<size_t>(teeth.face_vertices[static_cast<size_t>(k)])];
        t.lo = t.lo.cwiseMin(p), t.hi = t.hi.cwiseMax(p);
      }
    }
    tooth.push_back(std::move(t));
  }
  // The occlusal plane, y = a + b z (it rises towards the molars): the least-squares line
  // through every tooth's centre in (z, y), which runs between the arches because each has
  // as many teeth at each depth (16 and 16).
  std::sort(tooth.begin(), tooth.end(), [](const Tooth& a, const Tooth& b) { return a.centre.z() > b.centre.z(); });
  double sz = 0, sy = 0, szz = 0, szy = 0;
  for (const Tooth& t : tooth) sz += t.centre.z(), sy += t.centre.y(), szz += t.centre.z() * t.centre.z(), szy += t.centre.z() * t.centre.y();
  const double n = static_cast<double>(tooth.size());
  const double slope = (n * szy - sz * sy) / (n * szz - sz * sz), intercept = (sy - slope * sz) / n;
  auto above = [&](const Eigen::Vector3f& p) { return p.y() > intercept + slope * p.z(); };
  // The upper central incisors: the two front-most teeth above the plane.
  Eigen::Vector3f edge_front(0.0f, 1e30f, -1e30f);
  int found = 0;
  for (const Tooth& t : tooth)
    if (above(t.centre) && found < 2) {
      ++found;
      edge_front.y() = std::min(edge_front.y(), t.lo.y());
      edge_front.z() = std::max(edge_front.z(), t.hi.z());
    }
  const Eigen::Vector3f shift = incisor_edge_front - edge_front;

  const int base_vertex = head.vertex_count(), base_uv = static_cast<int>(head.uvs.size());
  for (const Eigen::Vector3f& p : teeth.positions) head.positions.push_back(p + shift);
  const bool uvs = !head.face_uvs.empty() && !teeth.face_uvs.empty();
  if (!head.face_uvs.empty() && !uvs) fail_in_file(teeth_obj, "has no UVs (the head has)");
  if (uvs) head.uvs.insert(head.uvs.end(), teeth.uvs.begin(), teeth.uvs.end());
  auto group = [&](const std::string& name) {
    int g = head.group_index(name);
    if (g < 0) {
      g = static_cast<int>(head.groups.size());
      head.groups.push_back(name);
    }
    return g;
  };
  auto append = [&](int f, const std::string& name) {
    head.face_sizes.push_back(offsets[f + 1] - offsets[f]);
    for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
      head.face_vertices.push_back(base_vertex + teeth.face_vertices[static_cast<size_t>(k)]);
      if (uvs) head.face_uvs.push_back(base_uv + teeth.face_uvs[static_cast<size_t>(k)]);
    }
    head.face_group.push_back(group(name));
  };
  for (const Tooth& t : tooth)
    for (int f : t.faces) append(f, above(t.centre) ? "teeth_upper" : "teeth_lower");
  for (int f : gums) append(f, above(face_centroid(teeth, offsets, f)) ? "gums_upper" : "gums_lower");
}

// Where the upper central incisors' edge sits below the lips' contact line (the origin):
// 3.4 mm, the mean display at rest of women under 30 (Vig & Brundo 1978, J. Prosthet. Dent.
// 39:502; men 1.9 mm). MakeHuman's helper puts it at 2.4 mm, inside the upper lip.
constexpr float kIncisorDisplayMm = 3.4f;
// ... and how far behind the upper lip's lining the teeth's labial face is.
constexpr float kLipClearanceMm = 1.0f;

// The helper teeth of a MakeHuman head (origin at the mouth, its lining marked) go and the
// modelled ones come in (add_modelled_teeth): edge kIncisorDisplayMm below the mouth line,
// labial face kLipClearanceMm behind the upper lip's lining. Shapes are renumbered with the mesh.
void replace_helper_teeth(GeneratedHead& head, const fs::path& teeth_obj) {
  head::Mesh& mesh = head.mesh;
  const int upper = mesh.group_index("teeth_upper"), lower = mesh.group_index("teeth_lower"),
            lining = mesh.group_index("mouth");
  float lining_back = 0.0f;  // the lining's depth behind the upper lip, at the midline
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (mesh.face_group[static_cast<size_t>(f)] != lining) continue;
    for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
      const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])];
      // The lip's inner face: within 2 cm of the mouth's front, not the cavity behind it.
      if (std::abs(p.x()) < 4.0f && p.y() > 0.0f && p.y() < 10.0f && p.z() > -20.0f) lining_back = std::min(lining_back, p.z());
    }
  }
  head::Extracted without = head::extract(mesh, [&](int f) {
    const int g = mesh.face_group[static_cast<size_t>(f)];
    return g != upper && g != lower;
  });
  std::vector<int> renumbered(static_cast<size_t>(mesh.vertex_count()), -1);
  for (size_t v = 0; v < without.original_vertex.size(); ++v)
    renumbered[static_cast<size_t>(without.original_vertex[v])] = static_cast<int>(v);
  for (head::Shape& shape : head.shapes)
    for (int& v : shape.vertices) {
      v = renumbered[static_cast<size_t>(v)];
      if (v < 0) throw Error("the MakeHuman head: shape " + shape.name + " moves a helper tooth");
    }
  // The ARKit shapes move the helper teeth too (jawOpen carries the lower ones): those
  // vertices go with the helper; the modelled lower teeth follow the rig's jaw instead.
  for (head::Shape& shape : head.arkit_shapes) {
    head::Shape kept{shape.name, {}, {}};
    for (size_t k = 0; k < shape.vertices.size(); ++k)
      if (const int v = renumbered[static_cast<size_t>(shape.vertices[k])]; v >= 0) {
        kept.vertices.push_back(v);
        kept.deltas.push_back(shape.deltas[k]);
      }
    shape = std::move(kept);
  }
  mesh = std::move(without.mesh);
  add_modelled_teeth(mesh, teeth_obj, Eigen::Vector3f(0.0f, -kIncisorDisplayMm, lining_back - kLipClearanceMm));
}

}  // namespace

std::map<int, Eigen::Vector3f> read_makehuman_target(const fs::path& file) {
  std::istringstream in(read_file(file, "a MakeHuman target"));
  std::map<int, Eigen::Vector3f> out;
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
    out[index] = Eigen::Vector3f(dx, dy, dz) * kMillimetresPerUnit;
  }
  return out;
}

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

GeneratedHead import_makehuman_head(const fs::path& makehuman_dir, const fs::path& binding,
                                    const fs::path& arkit_targets) {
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
  for (const auto& [file, name] : kShapeTargets)
    head.shapes.push_back(read_target(makehuman_dir / "targets" / file, name, region.original_vertex));
  if (!arkit_targets.empty()) {
    // ARKit's 52, then Oculus' 15 (core/shape_names.h order); viseme_sil is empty.
    if (!fs::is_directory(arkit_targets)) throw Error(arkit_targets.string() + ": not a folder (the hm08 ARKit targets)");
    for (const auto* set : {&arkit_shape_names(), &oculus_viseme_names()})
      for (const std::string& name : *set)
        head.arkit_shapes.push_back(
            read_target(arkit_targets / (name + ".target"), name, region.original_vertex, /*may_be_empty=*/true));
  }
  head.mesh = std::move(region.mesh);
  for (Eigen::Vector3f& p : head.mesh.positions) p -= origin;
  mark_mouth_interior(head.mesh);
  replace_helper_teeth(head, makehuman_dir / "teeth_base.obj");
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
  if (!head.arkit_shapes.empty()) {
    head::write_shapes(folder / "arkit.json", head.arkit_shapes);
    provenance
        << "\n`arkit.json` holds Apple ARKit's 52 blendshapes and Oculus' 15 visemes on the same vertices,\n"
        << "in mm: the TalkingHead project's MakeHuman targets for hm08 (`../shared/data/arkit/hm08-targets`,\n"
        << "MIT licence, (c) 2023-2024 Mika Suominen; the licence is `arkit-LICENSE` beside this file),\n"
        << "less the helper teeth the modelled ones replace. `speechface arkit` solves these shapes'\n"
        << "weights from the method's face (docs/retarget.md).\n";
  }
  write_file_atomic(folder / "PROVENANCE.md", provenance.str());
}

}  // namespace speechface::rig

#include "rig/makehuman_head.h"

#include <Eigen/Geometry>
#include <array>
#include <fstream>
#include <functional>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "core/shape_names.h"
#include "head/followers.h"
#include "rig/binding.h"

namespace speechface::rig {
namespace fs = std::filesystem;

namespace {

constexpr float kMillimetresPerUnit = 100.0f;  // MakeHuman's OBJ units are decimetres
// The neck's column at the cut: hm08's neck is 9.5 cm wide there (|x| <= 0.47 dm up to the
// jaw), its trapezius starts at |x| = 0.5 dm, 3 cm above the default cut at most.
constexpr float kNeckHalfWidthDm = 0.5f, kNeckCollarDm = 0.3f;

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


// A face's outward unit normal (Newell's method: counter-clockwise corners seen from outside).
Eigen::Vector3f face_normal(const head::Mesh& mesh, const std::vector<int>& offsets, int f) {
  const int n = offsets[f + 1] - offsets[f];
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  for (int k = 0; k < n; ++k)
    normal += mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(offsets[f] + k)])].cross(
        mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(offsets[f] + (k + 1) % n)])]);
  return normal.normalized();
}

Eigen::Vector3f face_centroid(const head::Mesh& mesh, const std::vector<int>& offsets, int f) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int k = offsets[f]; k < offsets[f + 1]; ++k) c += mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])];
  return c / static_cast<float>(offsets[f + 1] - offsets[f]);
}

// Moves the faces of group `from` that `take` picks into a new group `to`; returns how many.
int split_group(head::Mesh& mesh, const std::string& from, const std::string& to,
                const std::function<bool(const std::vector<int>& offsets, int face)>& take) {
  const int source = mesh.group_index(from), target = static_cast<int>(mesh.groups.size());
  mesh.groups.push_back(to);
  const std::vector<int> offsets = mesh.face_offsets();
  int moved = 0;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == source && take(offsets, f)) {
      mesh.face_group[static_cast<size_t>(f)] = target;
      ++moved;
    }
  return moved;
}

// MakeHuman's body mesh carries its own mouth bag (the skin folds in at the lips and lines
// the oral cavity). Those faces become group "mouth": a dark, wet inside (scene/materials.h
// maps it to the palate's material) instead of skin lit like a cheek. A face is inside the
// mouth when it lies behind the lips' front, within the cavity's reach, and faces the
// cavity's centre rather than away from the head.
void mark_mouth_interior(head::Mesh& mesh) {
  const Eigen::Vector3f cavity_centre(0.0f, -4.0f, -35.0f);
  split_group(mesh, "skin", "mouth", [&](const std::vector<int>& offsets, int f) {
    const Eigen::Vector3f centroid = face_centroid(mesh, offsets, f), normal = face_normal(mesh, offsets, f);
    const Eigen::Vector3f to_centre = cavity_centre - centroid;
    const bool within = std::abs(centroid.x()) < 45.0f && centroid.y() > -40.0f && centroid.y() < 30.0f &&
                        centroid.z() < -3.0f && to_centre.norm() < 70.0f;
    return within && normal.dot(to_centre.normalized()) > 0.2f;
  });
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


// The group called `name`, made when the mesh has none.
int group_named(head::Mesh& mesh, const std::string& name) {
  int g = mesh.group_index(name);
  if (g < 0) {
    g = static_cast<int>(mesh.groups.size());
    mesh.groups.push_back(name);
  }
  return g;
}

// Appends face f of `part` to `head` in `group`: its corners offset by `first_vertex` (where
// part's vertices were appended) and, when `first_uv` >= 0, its UVs by `first_uv`.
void append_face(head::Mesh& head, const head::Mesh& part, const std::vector<int>& offsets, int f, int first_vertex,
                 int first_uv, int group) {
  head.face_sizes.push_back(offsets[f + 1] - offsets[f]);
  for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
    head.face_vertices.push_back(first_vertex + part.face_vertices[static_cast<size_t>(k)]);
    if (first_uv >= 0) head.face_uvs.push_back(first_uv + part.face_uvs[static_cast<size_t>(k)]);
  }
  head.face_group.push_back(group);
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
  auto append = [&](int f, const std::string& name) {
    append_face(head, teeth, offsets, f, base_vertex, uvs ? base_uv : -1, group_named(head, name));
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
// labial face kLipClearanceMm behind the upper lip's lining. Shapes are renumbered with the mesh;
// returns each old vertex's new index (-1: a helper tooth's, gone).
std::vector<int> replace_helper_teeth(GeneratedHead& head, const fs::path& teeth_obj) {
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
  return renumbered;
}

// The roof of the mouth bag becomes its own object, "palate": the faces behind the upper
// incisors whose normal points down into the cavity (the hard and soft palate), so the rig
// names it and a scene can give it its own material. The rest of the bag stays "mouth".
void mark_palate(head::Mesh& mesh) {
  const int roof = split_group(mesh, "mouth", "palate", [&](const std::vector<int>& offsets, int f) {
    const Eigen::Vector3f c = face_centroid(mesh, offsets, f);
    return c.z() < -12.0f && c.y() > -2.0f && face_normal(mesh, offsets, f).y() < -0.5f;
  });
  if (roof == 0) throw Error("the MakeHuman head: no face of the mouth bag is its roof (no palate)");
}

// A MakeHuman proxy (.mhclo, the data README): its mesh, in base.obj's units, and per proxy
// vertex the (up to) three base.obj vertices it is fitted to with their weights.
struct Proxy {
  head::Mesh mesh;
  std::vector<std::array<int, 3>> of;
  std::vector<std::array<float, 3>> weights;
};

Proxy read_mhclo(const fs::path& mhclo, const head::Mesh& body) {
  std::istringstream in(read_file(mhclo, "a MakeHuman proxy"));
  std::string line, obj_name;
  std::array<float, 3> scale{1.0f, 1.0f, 1.0f};
  struct Line {
    std::array<int, 3> of;
    std::array<float, 3> w;
    Eigen::Vector3f offset;
  };
  std::vector<Line> lines;
  bool in_verts = false;
  int line_no = 0;
  auto vertex = [&](int i) -> const Eigen::Vector3f& {
    if (i < 0 || i >= body.vertex_count())
      throw Error(FileLoc{mhclo.string(), line_no, 1}, "vertex " + std::to_string(i) + " is not one of base.obj's");
    return body.positions[static_cast<size_t>(i)];
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream fields(line);
    std::string key;
    if (!(fields >> key) || key[0] == '#') {
      if (in_verts && !lines.empty()) in_verts = false;  // the first blank line ends the block
      continue;
    }
    if (in_verts) {
      std::istringstream numbers(line);
      std::vector<double> v;
      for (double x; numbers >> x;) v.push_back(x);
      if (v.empty()) {
        in_verts = false;  // a keyword (delete_verts ...) after the block
      } else {
        const auto index = [&](double x) {
          if (!(x >= 0.0 && x < 1e9) || x != std::floor(x))
            throw Error(FileLoc{mhclo.string(), line_no, 1}, "a vertex index must be a whole number >= 0");
          return static_cast<int>(x);
        };
        Line l{{}, {}, Eigen::Vector3f::Zero()};
        if (v.size() == 1 && numbers.eof()) {
          l.of.fill(index(v[0]));
          l.w = {1.0f, 0.0f, 0.0f};
        } else if (v.size() == 9 && numbers.eof()) {
          for (size_t k = 0; k < 3; ++k) {
            l.of[k] = index(v[k]);
            if (!(std::abs(v[3 + k]) <= 10.0) || !(std::abs(v[6 + k]) <= 10.0))
              throw Error(FileLoc{mhclo.string(), line_no, 1}, "weights and offsets must be finite numbers within +-10");
            l.w[k] = static_cast<float>(v[3 + k]);
            l.offset[static_cast<int>(k)] = static_cast<float>(v[6 + k]);
          }
        } else {
          throw Error(FileLoc{mhclo.string(), line_no, 1}, "expected \"i0 i1 i2 w0 w1 w2 dx dy dz\" or one vertex index");
        }
        for (int i : l.of) vertex(i);
        lines.push_back(l);
        continue;
      }
    }
    if (key == "obj_file") fields >> obj_name;
    if (key == "verts") in_verts = true;
    if (key == "x_scale" || key == "y_scale" || key == "z_scale") {
      int a = -1, b = -1;
      float denom = 0.0f;
      if (!(fields >> a >> b >> denom) || !(denom > 0.0f))
        throw Error(FileLoc{mhclo.string(), line_no, 1}, "expected \"" + key + " vA vB denominator\"");
      const int axis = key[0] - 'x';
      scale[static_cast<size_t>(axis)] = std::abs(vertex(a)[axis] - vertex(b)[axis]) / denom;
    }
  }
  if (obj_name.empty()) fail_in_file(mhclo, "names no obj_file");
  Proxy proxy;
  proxy.mesh = head::read_obj(mhclo.parent_path() / obj_name);
  if (static_cast<size_t>(proxy.mesh.vertex_count()) != lines.size())
    fail_in_file(mhclo, "fits " + std::to_string(lines.size()) + " vertices, but " + obj_name + " has " +
                            std::to_string(proxy.mesh.vertex_count()));
  for (size_t v = 0; v < lines.size(); ++v) {
    const Line& l = lines[v];
    Eigen::Vector3f p = l.offset.cwiseProduct(Eigen::Vector3f(scale[0], scale[1], scale[2]));
    for (size_t k = 0; k < 3; ++k) p += l.w[k] * body.positions[static_cast<size_t>(l.of[k])];
    proxy.mesh.positions[v] = p;
    proxy.of.push_back(l.of);
    proxy.weights.push_back(l.w);
  }
  return proxy;
}

// The proxies the default head wears, as (folder under proxies/, .mhclo, object name).
// The hair is drawn only where a scene asks ([head] hair = true, scene/materials.h).
const std::array<std::array<const char*, 3>, 3> kProxies = {{{"eyebrow001", "eyebrow001.mhclo", "eyebrows"},
                                                              {"eyelashes01", "eyelashes01.mhclo", "eyelashes"},
                                                              {"hair-short02", "short02.mhclo", "hair"}}};

// Appends a proxy to the head as one group, each vertex a follower of the skin: of the head
// vertices its .mhclo fits it to, or, where those are helpers the head does not keep (the
// eyelashes are copies of base.obj's lash helpers), of the three skin vertices nearest it,
// weighted by inverse distance. `head_of_body`: base.obj vertex -> head vertex (-1: none).
void add_proxy(GeneratedHead& head, const Proxy& proxy, const std::string& name, const std::vector<int>& head_of_body,
               const Eigen::Vector3f& origin) {
  head::Mesh& mesh = head.mesh;
  const int skin = mesh.group_index("skin");
  std::vector<char> on_skin(static_cast<size_t>(mesh.vertex_count()), 0);
  {
    const std::vector<int> offsets = mesh.face_offsets();
    for (int f = 0; f < mesh.face_count(); ++f)
      if (mesh.face_group[static_cast<size_t>(f)] == skin)
        for (int k = offsets[f]; k < offsets[f + 1]; ++k) on_skin[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])] = 1;
  }
  const int base_vertex = mesh.vertex_count(), base_uv = static_cast<int>(mesh.uvs.size());
  for (size_t v = 0; v < proxy.of.size(); ++v) {
    const Eigen::Vector3f p = proxy.mesh.positions[v] * kMillimetresPerUnit - origin;
    head::Follower f;
    f.vertex = base_vertex + static_cast<int>(v);
    bool fitted = true;
    for (size_t k = 0; k < 3; ++k) {
      const int h = proxy.weights[v][k] == 0.0f && k > 0 ? f.of[0] : head_of_body[static_cast<size_t>(proxy.of[v][k])];
      if (h < 0 || !on_skin[static_cast<size_t>(h)]) fitted = false;
      f.of[k] = h, f.weights[k] = proxy.weights[v][k];
    }
    if (!fitted) {
      std::array<std::pair<float, int>, 3> nearest;
      nearest.fill({1e30f, -1});
      for (int u = 0; u < base_vertex; ++u) {
        if (!on_skin[static_cast<size_t>(u)]) continue;
        const float d = (mesh.positions[static_cast<size_t>(u)] - p).norm();
        if (d < nearest[2].first) {
          nearest[2] = {d, u};
          std::sort(nearest.begin(), nearest.end());
        }
      }
      float total = 0.0f;
      for (const auto& [d, u] : nearest) total += 1.0f / std::max(d, 0.01f);
      for (size_t k = 0; k < 3; ++k)
        f.of[k] = nearest[k].second, f.weights[k] = 1.0f / std::max(nearest[k].first, 0.01f) / total;
    }
    mesh.positions.push_back(p);
    head.followers.push_back(f);
  }
  const bool uvs = !mesh.face_uvs.empty();
  if (uvs && proxy.mesh.face_uvs.empty()) throw Error("the MakeHuman proxy " + name + " has no UVs (the head has)");
  if (uvs) mesh.uvs.insert(mesh.uvs.end(), proxy.mesh.uvs.begin(), proxy.mesh.uvs.end());
  const int group = group_named(mesh, name);
  const std::vector<int> offsets = proxy.mesh.face_offsets();
  for (int f = 0; f < proxy.mesh.face_count(); ++f) append_face(mesh, proxy.mesh, offsets, f, base_vertex, uvs ? base_uv : -1, group);
}

// The head region of `body` (base.obj, read from `obj`): makehuman_head_region's.
head::Extracted head_region_of(const head::Mesh& body, const fs::path& obj, float neck_cut_dm) {
  std::vector<std::string> groups;
  for (const auto& [group, name] : part_names()) {
    if (body.group_index(group) < 0) fail_in_file(obj, "no group \"" + group + "\" (is this MakeHuman's hm08 base.obj?)");
    groups.push_back(group);
  }
  // Below the jaw the body widens into the trapezius, whose edge loops slope down to the
  // shoulders: a plane cut alone leaves their faces as spikes either side of the neck (issue
  // 32). Within kNeckCollarDm of the cut only the neck's own column is kept.
  head::Extracted head = head::extract_groups(body, groups, [&](const Eigen::Vector3f& p) {
    return p.y() > neck_cut_dm && (p.y() > neck_cut_dm + kNeckCollarDm || std::abs(p.x()) < kNeckHalfWidthDm);
  });
  for (Eigen::Vector3f& p : head.mesh.positions) p *= kMillimetresPerUnit;
  for (std::string& g : head.mesh.groups) g = part_names().at(g);
  return head;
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
  return head_region_of(head::read_obj(obj), obj, neck_cut_dm);
}


GeneratedHead import_makehuman_head(const fs::path& makehuman_dir, const fs::path& binding,
                                    const fs::path& arkit_targets) {
  const fs::path base_obj = makehuman_dir / "base.obj";
  const head::Mesh body = head::read_obj(base_obj);
  head::Extracted region = head_region_of(body, base_obj, kDefaultHeadNeckCutDm);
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
  const std::vector<int> renumbered = replace_helper_teeth(head, makehuman_dir / "teeth_base.obj");
  mark_palate(head.mesh);
  // The brows and lashes follow the skin (head/followers.h): every shape, the ones read
  // above and the rig's difference shapes, moves them with it.
  {
    std::vector<int> head_of_body(static_cast<size_t>(body.vertex_count()), -1);
    for (size_t v = 0; v < region.original_vertex.size(); ++v)
      head_of_body[static_cast<size_t>(region.original_vertex[v])] = renumbered[v];
    for (const auto& [folder, file, name] : kProxies)
      add_proxy(head, read_mhclo(makehuman_dir / "proxies" / folder / file, body), name, head_of_body, origin);
    for (auto* shapes : {&head.shapes, &head.arkit_shapes})
      for (head::Shape& shape : *shapes) head::spread_to_followers(shape.vertices, shape.deltas, head.followers);
  }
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
      << "build` from them and assets/model. CC0 needs no attribution; this file says where it came from.\n\n"
      << "The groups `eyebrows` and `eyelashes` are MakeHuman's CC0 proxies `eyebrow001` and `eyelashes01`\n"
      << "(`proxies/` of the same folder), placed by their `.mhclo` fitting on base.obj; `followers.json` binds\n"
      << "each of their vertices to the skin so every shape moves them (head/followers.h). The palate is the\n"
      << "roof of base.obj's own mouth bag. The rig's textures (`rig/skin.png`, `rig/eyebrows.png`,\n"
      << "`rig/eyelashes.png`) are MakeHuman's CC0 `skins/young_caucasian_female` diffuse texture and the two\n"
      << "proxies' textures, copied by `rig build --texture` (tools/make-default-head). `rig/eye_left.png`\n"
      << "(both eyes use it) is MakeHuman's CC0 `proxies/eyes-high-poly/brown_eye.png`, copied the same way;\n"
      << "the renderer finds one of its two irises and reads it by the gaze angle (render/textures.h).\n";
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

#include "head/mesh.h"

#include <tiny_obj_loader.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"

namespace speechface::head {

std::vector<int> Mesh::face_offsets() const {
  std::vector<int> offsets(face_sizes.size() + 1, 0);
  std::partial_sum(face_sizes.begin(), face_sizes.end(), offsets.begin() + 1);
  return offsets;
}

int Mesh::group_index(const std::string& name) const {
  const auto it = std::find(groups.begin(), groups.end(), name);
  return it == groups.end() ? -1 : static_cast<int>(it - groups.begin());
}

void validate(const Mesh& mesh, const std::string& what) {
  const auto bad = [&](const std::string& message) { throw Error(what + ": " + message); };
  const std::size_t faces = mesh.face_sizes.size();
  std::size_t corners = 0;
  for (std::size_t f = 0; f < faces; ++f) {
    if (mesh.face_sizes[f] < 3)
      bad("face " + std::to_string(f) + " has " + std::to_string(mesh.face_sizes[f]) +
          " corners, expected 3 or more");
    corners += static_cast<std::size_t>(mesh.face_sizes[f]);
  }
  if (corners != mesh.face_vertices.size())
    bad("face sizes add up to " + std::to_string(corners) + " corners but face_vertices has " +
        std::to_string(mesh.face_vertices.size()));
  if (!mesh.face_uvs.empty() && mesh.face_uvs.size() != corners)
    bad("face_uvs has " + std::to_string(mesh.face_uvs.size()) + " entries, expected 0 or " +
        std::to_string(corners));
  if (mesh.face_group.size() != faces)
    bad("face_group has " + std::to_string(mesh.face_group.size()) + " entries, expected " +
        std::to_string(faces));
  const auto check_range = [&](const std::vector<int>& indices, std::size_t size, const char* array,
                               const char* target) {
    for (std::size_t i = 0; i < indices.size(); ++i)
      if (indices[i] < 0 || static_cast<std::size_t>(indices[i]) >= size)
        bad(std::string(array) + "[" + std::to_string(i) + "] = " + std::to_string(indices[i]) +
            " is outside the " + std::to_string(size) + " " + target);
  };
  check_range(mesh.face_vertices, mesh.positions.size(), "face_vertices", "positions");
  check_range(mesh.face_uvs, mesh.uvs.size(), "face_uvs", "uvs");
  check_range(mesh.face_group, mesh.groups.size(), "face_group", "groups");
}

// ---------------------------------------------------------------------------------------
// OBJ reading. tinyobjloader's callback interface hands us every record in file order with
// raw OBJ indices, so polygons stay polygons and we resolve (relative) indices ourselves;
// the byte position of the stream after each record gives the line for error messages.
namespace {

struct ObjReader {
  std::filesystem::path path;
  std::string text;
  std::vector<std::size_t> line_starts;  // byte offset of each line's first character
  std::istringstream* stream = nullptr;

  Mesh mesh;
  std::map<std::string, int> group_ids;
  std::string current_group = "default";
  std::vector<int> face_lines;  // per face, its line (for errors found at the end)
  int faces_with_uvs = 0;
  std::vector<bool> face_has_uvs;
  std::string error;  // first error; callbacks cannot throw through tinyobjloader's C code

  void index_lines() {
    line_starts.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      // The same line ends as tinyobjloader: \n, \r\n or a lone \r.
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
      if (text[i] == '\n' || text[i] == '\r') line_starts.push_back(i + 1);
    }
  }

  // The line of the record just parsed: the stream stands at the start of the next one.
  int current_line() const {
    const std::streamoff next = stream->tellg();
    if (next <= 0) return static_cast<int>(line_starts.size());  // at end of file
    const auto it = std::upper_bound(line_starts.begin(), line_starts.end(),
                                     static_cast<std::size_t>(next - 1));
    return static_cast<int>(it - line_starts.begin());
  }

  std::string_view line_text(int line) const {
    const std::size_t begin = line_starts[static_cast<std::size_t>(line - 1)];
    std::size_t end = begin;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    return std::string_view(text).substr(begin, end - begin);
  }

  void fail(int line, const std::string& message) {
    if (error.empty()) error = FileLoc{path.string(), line, 0}.str() + ": " + message;
  }

  // tinyobjloader reads a missing or malformed number as 0; check the text ourselves.
  void check_numbers(int line, int at_least, int at_most, const char* record) {
    std::string_view rest = line_text(line);
    rest.remove_prefix(std::min(rest.find_first_not_of(" \t"), rest.size()));
    rest.remove_prefix(std::min(rest.find_first_of(" \t"), rest.size()));  // the keyword
    int count = 0;
    while (true) {
      rest.remove_prefix(std::min(rest.find_first_not_of(" \t"), rest.size()));
      if (rest.empty() || rest.front() == '#') break;
      const std::size_t length = std::min(rest.find_first_of(" \t"), rest.size());
      std::string_view field = rest.substr(0, length);
      if (field.front() == '+') field.remove_prefix(1);
      float value = 0;
      const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(value)) {
        fail(line, "`" + std::string(record) + "` field " + std::to_string(count + 1) + " is \"" +
                       std::string(rest.substr(0, length)) + "\", expected a finite number");
        return;
      }
      ++count;
      rest.remove_prefix(length);
    }
    if (count < at_least || count > at_most)
      fail(line, "`" + std::string(record) + "` has " + std::to_string(count) +
                     " numbers, expected " + std::to_string(at_least) + " to " +
                     std::to_string(at_most));
  }

  static ObjReader& self(void* user) { return *static_cast<ObjReader*>(user); }

  static void on_vertex(void* user, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z,
                        tinyobj::real_t) {
    ObjReader& r = self(user);
    r.check_numbers(r.current_line(), 3, 7, "v");  // x y z [w] or x y z r g b
    r.mesh.positions.emplace_back(x, y, z);
  }

  static void on_texcoord(void* user, tinyobj::real_t u, tinyobj::real_t v, tinyobj::real_t) {
    ObjReader& r = self(user);
    r.check_numbers(r.current_line(), 1, 3, "vt");
    r.mesh.uvs.emplace_back(u, v);
  }

  // Raw OBJ index -> 0-based: positive counts from 1, negative back from the last record
  // read so far; 0 means absent or unparsable.
  static int resolve(int raw, std::size_t defined) {
    if (raw > 0) return raw - 1;
    if (raw < 0) return static_cast<int>(defined) + raw;
    return -1;
  }

  static void on_face(void* user, tinyobj::index_t* indices, int count) {
    ObjReader& r = self(user);
    const int line = r.current_line();
    if (count < 3) {
      r.fail(line, "face has " + std::to_string(count) + " vertices, expected 3 or more");
      return;
    }
    int with_uv = 0;
    for (int i = 0; i < count; ++i) {
      const tinyobj::index_t& corner = indices[i];
      const int v = resolve(corner.vertex_index, r.mesh.positions.size());
      if (corner.vertex_index == 0 || v < 0) {
        r.fail(line, "face corner " + std::to_string(i + 1) +
                         " has no valid vertex index (expected 1-based or negative)");
        return;
      }
      r.mesh.face_vertices.push_back(v);
      if (corner.texcoord_index != 0) {
        const int t = resolve(corner.texcoord_index, r.mesh.uvs.size());
        if (t < 0) {
          r.fail(line, "face corner " + std::to_string(i + 1) + " has an invalid texture index");
          return;
        }
        r.mesh.face_uvs.push_back(t);
        ++with_uv;
      }
    }
    if (with_uv != 0 && with_uv != count) {
      r.fail(line, "face gives texture coordinates for only some of its corners");
      return;
    }
    if (with_uv != 0) ++r.faces_with_uvs;
    r.face_has_uvs.push_back(with_uv != 0);
    auto [it, added] =
        r.group_ids.try_emplace(r.current_group, static_cast<int>(r.mesh.groups.size()));
    if (added) r.mesh.groups.push_back(r.current_group);
    r.mesh.face_sizes.push_back(count);
    r.mesh.face_group.push_back(it->second);
    r.face_lines.push_back(line);
  }

  static void on_group(void* user, const char** names, int count) {
    ObjReader& r = self(user);
    std::string name;
    for (int i = 0; i < count; ++i) {
      if (i > 0) name += ' ';
      name.append(names[i]);
    }
    r.current_group = name.empty() ? "default" : name;
  }

  static void on_object(void* user, const char* name) {
    ObjReader& r = self(user);
    std::string trimmed(name);
    trimmed.erase(trimmed.find_last_not_of(" \t") + 1);
    r.current_group = trimmed.empty() ? "default" : trimmed;
  }

  // Checks that need the whole file: forward references and faces without UVs.
  void finish() {
    const std::vector<int> offsets = mesh.face_offsets();
    for (std::size_t f = 0; f < mesh.face_sizes.size() && error.empty(); ++f)
      for (int c = offsets[f]; c < offsets[f + 1]; ++c) {
        const auto uc = static_cast<std::size_t>(c);
        if (static_cast<std::size_t>(mesh.face_vertices[uc]) >= mesh.positions.size()) {
          fail(face_lines[f], "vertex index " + std::to_string(mesh.face_vertices[uc] + 1) +
                                  " is beyond the file's " + std::to_string(mesh.positions.size()) +
                                  " vertices");
          break;
        }
      }
    if (error.empty() && faces_with_uvs != 0 && faces_with_uvs != mesh.face_count()) {
      const auto odd = std::find(face_has_uvs.begin(), face_has_uvs.end(), !face_has_uvs.front());
      const auto f = static_cast<std::size_t>(odd - face_has_uvs.begin());
      fail(face_lines[f], std::string("face ") + (*odd ? "has" : "lacks") +
                              " texture coordinates unlike the first face (line " +
                              std::to_string(face_lines.front()) + "); expected all or none");
    }
    if (error.empty() && faces_with_uvs == mesh.face_count())
      for (std::size_t i = 0; i < mesh.face_uvs.size(); ++i)
        if (static_cast<std::size_t>(mesh.face_uvs[i]) >= mesh.uvs.size()) {
          const auto face = static_cast<std::size_t>(
              std::upper_bound(offsets.begin(), offsets.end(), static_cast<int>(i)) -
              offsets.begin() - 1);
          fail(face_lines[face], "texture index " + std::to_string(mesh.face_uvs[i] + 1) +
                                     " is beyond the file's " + std::to_string(mesh.uvs.size()) +
                                     " texture coordinates");
          break;
        }
  }
};

}  // namespace

Mesh read_obj(const std::filesystem::path& path) {
  ObjReader reader;
  reader.path = path;
  reader.text = read_file(path, "the OBJ file");
  reader.index_lines();
  std::istringstream stream(reader.text);
  reader.stream = &stream;

  tinyobj::callback_t callbacks;
  callbacks.vertex_cb = &ObjReader::on_vertex;
  callbacks.texcoord_cb = &ObjReader::on_texcoord;
  callbacks.index_cb = &ObjReader::on_face;
  callbacks.group_cb = &ObjReader::on_group;
  callbacks.object_cb = &ObjReader::on_object;
  std::string warnings, errors;
  const bool parsed =
      tinyobj::LoadObjWithCallback(stream, callbacks, &reader, nullptr, &warnings, &errors);
  if (!parsed) fail_in_file(path, "tinyobjloader: " + errors);
  if (reader.error.empty()) reader.finish();
  if (!reader.error.empty()) throw Error(reader.error);
  if (reader.mesh.face_count() == 0) fail_in_file(path, "no faces (expected `f` records)");
  if (reader.faces_with_uvs == 0) {
    reader.mesh.face_uvs.clear();
    reader.mesh.uvs.clear();
  }
  return std::move(reader.mesh);
}

// ---------------------------------------------------------------------------------------
namespace {

void append_float(std::string& out, float value) {
  char buffer[32];
  // Shortest text that reads back as the same float: deterministic and lossless.
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace

void write_obj(const std::filesystem::path& path, const Mesh& mesh) {
  validate(mesh, path.string());
  std::string out = "# speechface mesh: " + std::to_string(mesh.positions.size()) + " vertices, " +
                    std::to_string(mesh.face_count()) + " faces\n";
  for (const Eigen::Vector3f& p : mesh.positions) {
    out += "v ";
    append_float(out, p.x());
    out += ' ';
    append_float(out, p.y());
    out += ' ';
    append_float(out, p.z());
    out += '\n';
  }
  for (const Eigen::Vector2f& t : mesh.uvs) {
    out += "vt ";
    append_float(out, t.x());
    out += ' ';
    append_float(out, t.y());
    out += '\n';
  }
  const bool with_uvs = !mesh.face_uvs.empty();
  int group = -1;
  std::size_t corner = 0;
  for (std::size_t f = 0; f < mesh.face_sizes.size(); ++f) {
    if (mesh.face_group[f] != group) {
      group = mesh.face_group[f];
      out += "g " + mesh.groups[static_cast<std::size_t>(group)] + '\n';
    }
    out += 'f';
    for (int i = 0; i < mesh.face_sizes[f]; ++i, ++corner) {
      out += ' ' + std::to_string(mesh.face_vertices[corner] + 1);
      if (with_uvs) out += '/' + std::to_string(mesh.face_uvs[corner] + 1);
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

// ---------------------------------------------------------------------------------------
Extracted extract(const Mesh& mesh, const std::function<bool(int face)>& keep_face) {
  validate(mesh, "extract");
  const std::vector<int> offsets = mesh.face_offsets();
  const bool with_uvs = !mesh.face_uvs.empty();
  std::vector<int> vertex_map(mesh.positions.size(), -1), uv_map(mesh.uvs.size(), -1),
      group_map(mesh.groups.size(), -1);
  Extracted result;
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (!keep_face(f)) continue;
    result.original_face.push_back(f);
    for (int c = offsets[static_cast<std::size_t>(f)]; c < offsets[static_cast<std::size_t>(f) + 1];
         ++c) {
      vertex_map[static_cast<std::size_t>(mesh.face_vertices[static_cast<std::size_t>(c)])] = 0;
      if (with_uvs)
        uv_map[static_cast<std::size_t>(mesh.face_uvs[static_cast<std::size_t>(c)])] = 0;
    }
    group_map[static_cast<std::size_t>(mesh.face_group[static_cast<std::size_t>(f)])] = 0;
  }
  // Renumber in ascending original order: keeps the source's locality and is deterministic.
  Mesh& out = result.mesh;
  for (std::size_t v = 0; v < vertex_map.size(); ++v)
    if (vertex_map[v] == 0) {
      vertex_map[v] = static_cast<int>(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
      result.original_vertex.push_back(static_cast<int>(v));
    }
  for (std::size_t t = 0; t < uv_map.size(); ++t)
    if (uv_map[t] == 0) {
      uv_map[t] = static_cast<int>(out.uvs.size());
      out.uvs.push_back(mesh.uvs[t]);
    }
  for (std::size_t g = 0; g < group_map.size(); ++g)
    if (group_map[g] == 0) {
      group_map[g] = static_cast<int>(out.groups.size());
      out.groups.push_back(mesh.groups[g]);
    }
  for (const int f : result.original_face) {
    const auto uf = static_cast<std::size_t>(f);
    out.face_sizes.push_back(mesh.face_sizes[uf]);
    out.face_group.push_back(group_map[static_cast<std::size_t>(mesh.face_group[uf])]);
    for (int c = offsets[uf]; c < offsets[uf + 1]; ++c) {
      const auto uc = static_cast<std::size_t>(c);
      out.face_vertices.push_back(vertex_map[static_cast<std::size_t>(mesh.face_vertices[uc])]);
      if (with_uvs) out.face_uvs.push_back(uv_map[static_cast<std::size_t>(mesh.face_uvs[uc])]);
    }
  }
  return result;
}

Extracted extract_groups(const Mesh& mesh, std::span<const std::string> groups,
                         const std::function<bool(const Eigen::Vector3f&)>& keep_vertex) {
  std::vector<char> wanted(mesh.groups.size(), 0);
  for (const std::string& name : groups) {
    const int g = mesh.group_index(name);
    if (g < 0) {
      std::string known;
      for (const std::string& other : mesh.groups) known += (known.empty() ? "" : ", ") + other;
      throw Error("mesh has no group \"" + name + "\" (groups: " + known + ")");
    }
    wanted[static_cast<std::size_t>(g)] = 1;
  }
  const std::vector<int> offsets = mesh.face_offsets();
  return extract(mesh, [&](int f) {
    const auto uf = static_cast<std::size_t>(f);
    if (!wanted[static_cast<std::size_t>(mesh.face_group[uf])]) return false;
    if (!keep_vertex) return true;
    for (int c = offsets[uf]; c < offsets[uf + 1]; ++c)
      if (!keep_vertex(mesh.positions[static_cast<std::size_t>(
              mesh.face_vertices[static_cast<std::size_t>(c)])]))
        return false;
    return true;
  });
}

// ---------------------------------------------------------------------------------------
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  }
  void unite(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (std::uint64_t{lo} << 32) | hi;
}

struct EdgeUse {
  int faces = 0;
  int forward = 0;  // faces that traverse it from the lower to the higher vertex index
};

constexpr std::size_t kMaxExamples = 5;

}  // namespace

MeshCheck check_mesh(const Mesh& mesh) {
  validate(mesh, "check_mesh");
  MeshCheck check;
  const auto note = [&](const std::string& example) {
    if (check.examples.size() < kMaxExamples) check.examples.push_back(example);
  };
  const std::vector<int> offsets = mesh.face_offsets();
  const auto corner_vertex = [&](std::size_t f, int i) {
    return mesh.face_vertices[static_cast<std::size_t>(offsets[f] + i)];
  };

  std::vector<char> referenced(mesh.positions.size(), 0);
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.face_vertices.size());
  std::vector<std::uint64_t> edge_order;  // first-seen order, so the report is deterministic
  for (std::size_t f = 0; f < mesh.face_sizes.size(); ++f) {
    const int n = mesh.face_sizes[f];
    bool repeated = false;
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    double longest = 0;
    for (int i = 0; i < n; ++i) {
      const int a = corner_vertex(f, i), b = corner_vertex(f, (i + 1) % n);
      referenced[static_cast<std::size_t>(a)] = 1;
      for (int j = i + 1; j < n; ++j) repeated |= corner_vertex(f, j) == a;
      const Eigen::Vector3d pa = mesh.positions[static_cast<std::size_t>(a)].cast<double>();
      const Eigen::Vector3d pb = mesh.positions[static_cast<std::size_t>(b)].cast<double>();
      newell += pa.cross(pb);
      longest = std::max(longest, (pb - pa).norm());
      if (a == b) continue;
      auto [it, added] = edges.try_emplace(edge_key(a, b));
      if (added) edge_order.push_back(it->first);
      ++it->second.faces;
      it->second.forward += a < b ? 1 : 0;
    }
    // |Newell vector| is twice the area; relative to the longest edge so units do not matter.
    const bool flat = longest == 0 || newell.norm() <= 1e-6 * longest * longest;
    if (repeated || flat) {
      ++check.degenerate_faces;
      note("degenerate face " + std::to_string(f) +
           (repeated ? " (repeated vertex)" : " (zero area)"));
    }
  }

  UnionFind boundary(mesh.positions.size());
  std::vector<char> on_boundary(mesh.positions.size(), 0);
  check.edges = static_cast<int>(edges.size());
  for (const std::uint64_t key : edge_order) {
    const EdgeUse& use = edges[key];
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    const std::string name = "edge " + std::to_string(a) + "-" + std::to_string(b);
    if (use.faces == 1) {
      ++check.boundary_edges;
      boundary.unite(a, b);
      on_boundary[static_cast<std::size_t>(a)] = on_boundary[static_cast<std::size_t>(b)] = 1;
    } else if (use.faces > 2) {
      ++check.non_manifold_edges;
      note("non-manifold " + name + " (" + std::to_string(use.faces) + " faces)");
    } else if (use.forward != 1) {
      ++check.inconsistent_edges;
      note("inconsistently oriented " + name);
    }
  }
  std::map<int, int> loop_edges;  // boundary component root -> edge count
  for (const std::uint64_t key : edge_order)
    if (edges[key].faces == 1) ++loop_edges[boundary.find(static_cast<int>(key >> 32))];
  for (const auto& [root, count] : loop_edges) check.boundary_loops.push_back(count);
  std::sort(check.boundary_loops.rbegin(), check.boundary_loops.rend());

  // Fans around each vertex: corners at v are joined when their faces share an edge at v.
  std::vector<int> corner_offsets(mesh.positions.size() + 1, 0);
  for (const int v : mesh.face_vertices) ++corner_offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(corner_offsets.begin(), corner_offsets.end(), corner_offsets.begin());
  std::vector<int> corner_face(mesh.face_vertices.size());
  {
    std::vector<int> fill(corner_offsets.begin(), corner_offsets.end() - 1);
    for (std::size_t f = 0; f < mesh.face_sizes.size(); ++f)
      for (int i = 0; i < mesh.face_sizes[f]; ++i)
        corner_face[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(corner_vertex(f, i))]++)] = static_cast<int>(f);
  }
  std::vector<int> neighbours_a, neighbours_b;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!referenced[v]) {
      ++check.unreferenced_vertices;
      continue;
    }
    const int begin = corner_offsets[v], end = corner_offsets[v + 1];
    const auto count = static_cast<std::size_t>(end - begin);
    if (count < 2) continue;
    // For each face at v: the vertices before and after v in that face.
    neighbours_a.assign(count, -1);
    neighbours_b.assign(count, -1);
    for (std::size_t k = 0; k < count; ++k) {
      const auto f = static_cast<std::size_t>(corner_face[static_cast<std::size_t>(begin) + k]);
      const int n = mesh.face_sizes[f];
      for (int i = 0; i < n; ++i)
        if (corner_vertex(f, i) == static_cast<int>(v)) {
          neighbours_a[k] = corner_vertex(f, (i + n - 1) % n);
          neighbours_b[k] = corner_vertex(f, (i + 1) % n);
          break;
        }
    }
    UnionFind fans(count);
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t j = i + 1; j < count; ++j)
        if (neighbours_a[i] == neighbours_a[j] || neighbours_a[i] == neighbours_b[j] ||
            neighbours_b[i] == neighbours_a[j] || neighbours_b[i] == neighbours_b[j])
          fans.unite(static_cast<int>(i), static_cast<int>(j));
    int roots = 0;
    for (std::size_t i = 0; i < count; ++i)
      roots += fans.find(static_cast<int>(i)) == static_cast<int>(i);
    if (roots > 1) {
      ++check.non_manifold_vertices;
      note("vertex " + std::to_string(v) + " joins " + std::to_string(roots) + " separate fans");
    }
  }
  return check;
}

std::string MeshCheck::summary() const {
  std::string s = std::to_string(edges) + " edges, " + std::to_string(boundary_edges) +
                  " boundary edges in " + std::to_string(boundary_loops.size()) + " holes, " +
                  std::to_string(non_manifold_edges) + " non-manifold edges, " +
                  std::to_string(inconsistent_edges) + " inconsistently oriented edges, " +
                  std::to_string(non_manifold_vertices) + " non-manifold vertices, " +
                  std::to_string(degenerate_faces) + " degenerate faces, " +
                  std::to_string(unreferenced_vertices) + " unreferenced vertices";
  for (const std::string& example : examples) s += "\n  " + example;
  return s;
}

}  // namespace speechface::head

#include "rig/binding.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <toml++/toml.h>

#include "core/atomic_file.h"
#include "core/toml_place.h"
#include "core/error.h"

namespace speechface::rig {


namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5), as
// barycentric weights of a, b, c.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

Eigen::Vector3f point_of(const head::Mesh& mesh, const std::array<int, 3>& v, const Eigen::Vector3f& w) {
  return mesh.positions[static_cast<size_t>(v[0])] * w[0] + mesh.positions[static_cast<size_t>(v[1])] * w[1] +
         mesh.positions[static_cast<size_t>(v[2])] * w[2];
}

FileLoc loc_of(const std::filesystem::path& path, const toml::source_region& region) { return toml_place(path, region); }

}  // namespace

MarkerBinding nearest_surface_point(const head::Mesh& mesh, const Eigen::Vector3f& p, std::span<const int> groups) {
  const std::vector<int> offsets = mesh.face_offsets();
  MarkerBinding best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q = p.cast<double>();
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (!groups.empty() &&
        std::find(groups.begin(), groups.end(), mesh.face_group[static_cast<size_t>(f)]) == groups.end())
      continue;
    const int* corners = &mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(f)])];
    for (int t = 0; t + 2 < mesh.face_sizes[static_cast<size_t>(f)]; ++t) {
      const std::array<int, 3> v = {corners[0], corners[t + 1], corners[t + 2]};
      const Eigen::Vector3d a = mesh.positions[static_cast<size_t>(v[0])].cast<double>();
      const Eigen::Vector3d b = mesh.positions[static_cast<size_t>(v[1])].cast<double>();
      const Eigen::Vector3d c = mesh.positions[static_cast<size_t>(v[2])].cast<double>();
      const Eigen::Vector3d w = closest_on_triangle(q, a, b, c);
      const double d2 = (a * w[0] + b * w[1] + c * w[2] - q).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best.face = f;
        best.vertices = v;
        best.barycentric = w.cast<float>();
      }
    }
  }
  if (best.face < 0) throw Error("marker binding: the mesh has no faces to bind markers to");
  best.position = point_of(mesh, best.vertices, best.barycentric);
  return best;
}

std::vector<MarkerBinding> read_binding(const std::filesystem::path& path, const head::Mesh& mesh) {
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw Error(loc_of(path, e.source()), std::string(e.description()));
  } catch (const std::exception& e) {
    fail_in_file(path, e.what());
  }
  const auto fail = [&](const toml::source_region& where, const std::string& message) -> void {
    throw Error(loc_of(path, where), message);
  };
  const auto vector3 = [&](const toml::node& node, const std::string& what) {
    const toml::array* array = node.as_array();
    if (!array || array->size() != 3) fail(node.source(), what + " must be an array of 3 numbers");
    Eigen::Vector3f v;
    for (size_t i = 0; i < 3; ++i) {
      const std::optional<double> x = (*array)[i].value<double>();
      if (!x || !std::isfinite(*x)) fail((*array)[i].source(), what + " must be an array of 3 finite numbers");
      v[static_cast<int>(i)] = static_cast<float>(*x);
    }
    return v;
  };

  std::vector<int> snap_groups;
  const toml::table* markers = nullptr;
  for (const auto& [key, node] : root) {
    const std::string_view k = key.str();
    if (k == "format") {
      if (node.value<std::string>() != std::optional<std::string>("speechface-binding"))
        fail(node.source(), "format must be \"speechface-binding\"");
    } else if (k == "version") {
      if (node.value<int64_t>() != std::optional<int64_t>(1)) fail(node.source(), "version must be 1 (the only one this build reads)");
    } else if (k == "units" || k == "side" || k == "mesh") {
      if (!node.is_string()) fail(node.source(), std::string(k) + " must be a string");
      if (k == "side" && node.value<std::string>() != std::optional<std::string>("left") &&
          node.value<std::string>() != std::optional<std::string>("right"))
        fail(node.source(), "side must be \"left\" or \"right\"");
    } else if (k == "snap_groups") {
      const toml::array* array = node.as_array();
      if (!array) fail(node.source(), "snap_groups must be an array of group names");
      for (const toml::node& g : *array) {
        const std::optional<std::string> name = g.value<std::string>();
        if (!name) fail(g.source(), "snap_groups must hold strings");
        const int index = mesh.group_index(*name);
        if (index < 0) fail(g.source(), "the mesh has no group \"" + *name + "\"");
        snap_groups.push_back(index);
      }
    } else if (k == "markers") {
      markers = node.as_table();
      if (!markers) fail(node.source(), "markers must be a table of marker tables");
    } else {
      fail(key.source(), "unknown key \"" + std::string(k) +
                             "\" (expected format, version, units, side, mesh, snap_groups, markers)" +
                             did_you_mean(k, {"format", "version", "units", "side", "mesh", "snap_groups", "markers"}));
    }
  }
  if (!markers) fail_in_file(path, "no [markers] table: a binding places at least one marker");

  std::set<std::string> known(face_marker_names().begin(), face_marker_names().end());
  known.insert(head_marker_names().begin(), head_marker_names().end());
  const std::vector<int> offsets = mesh.face_offsets();
  std::vector<MarkerBinding> result;
  for (const auto& [key, node] : *markers) {
    const std::string name(key.str());
    if (!known.count(name))
      fail(key.source(), "unknown marker \"" + name + "\" (expected one of the paper's layout: lip_upper ... head_4)" +
                             did_you_mean(name, std::vector<std::string>(known.begin(), known.end())));
    const toml::table* marker = node.as_table();
    if (!marker) fail(node.source(), "marker " + name + " must be a table with position or face + barycentric");
    const toml::node* position = nullptr;
    const toml::node* face = nullptr;
    const toml::node* barycentric = nullptr;
    const toml::node* triangle = nullptr;
    for (const auto& [mk, mv] : *marker) {
      if (mk.str() == "position") position = &mv;
      else if (mk.str() == "face") face = &mv;
      else if (mk.str() == "barycentric") barycentric = &mv;
      else if (mk.str() == "triangle") triangle = &mv;
      else
        fail(mk.source(), "unknown key \"" + std::string(mk.str()) + "\" in marker " + name +
                              " (expected position, or face + barycentric [+ triangle])" +
                              did_you_mean(mk.str(), {"position", "face", "barycentric", "triangle"}));
    }
    MarkerBinding binding;
    if (face || barycentric || triangle) {
      if (position) fail(position->source(), "marker " + name + " has both position and face: give one");
      if (!face || !barycentric) fail(marker->source(), "marker " + name + " needs both face and barycentric");
      const std::optional<int64_t> f = face->value<int64_t>();
      if (!f || *f < 0 || *f >= mesh.face_count())
        fail(face->source(), "face must be an index in 0.." + std::to_string(mesh.face_count() - 1));
      const int fi = static_cast<int>(*f);
      const int size = mesh.face_sizes[static_cast<size_t>(fi)];
      int t = 0;
      if (triangle) {
        const std::optional<int64_t> tv = triangle->value<int64_t>();
        if (!tv || *tv < 0 || *tv > size - 3)
          fail(triangle->source(), "triangle must be in 0.." + std::to_string(size - 3) + " for this face");
        t = static_cast<int>(*tv);
      }
      const Eigen::Vector3f w = vector3(*barycentric, "barycentric");
      if (w.minCoeff() < -1e-4f || std::abs(w.sum() - 1.0f) > 1e-3f)
        fail(barycentric->source(), "barycentric weights must be >= 0 and sum to 1");
      const int* corners = &mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(fi)])];
      binding.face = fi;
      binding.vertices = {corners[0], corners[t + 1], corners[t + 2]};
      binding.barycentric = w / w.sum();
      binding.position = point_of(mesh, binding.vertices, binding.barycentric);
    } else if (position) {
      binding = nearest_surface_point(mesh, vector3(*position, "position"), snap_groups);
    } else {
      fail(marker->source(), "marker " + name + " needs position, or face + barycentric");
    }
    binding.name = name;
    result.push_back(std::move(binding));
  }
  // In the layout's order (TOML tables do not keep the file's order).
  std::vector<std::string> order = face_marker_names();
  order.insert(order.end(), head_marker_names().begin(), head_marker_names().end());
  const auto rank = [&](const MarkerBinding& b) { return std::find(order.begin(), order.end(), b.name) - order.begin(); };
  std::sort(result.begin(), result.end(), [&](const MarkerBinding& a, const MarkerBinding& b) { return rank(a) < rank(b); });
  return result;
}

namespace {
void append_number(std::string& out, float value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, end);
  if (text.find_first_of(".e") == std::string::npos && text.find("inf") == std::string::npos) text += ".0";
  out += text;
}
}  // namespace

void write_binding(const std::filesystem::path& path, const BindingHeader& header,
                   std::span<const MarkerPlacement> markers) {
  std::string out;
  size_t start = 0;
  while (start < header.comment.size()) {
    const size_t end = header.comment.find('\n', start);
    const std::string line = header.comment.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += line.empty() ? "#\n" : "# " + line + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  out += "format = \"speechface-binding\"\nversion = 1\n";
  if (!header.units.empty()) out += "units = \"" + header.units + "\"\n";
  if (!header.side.empty()) out += "side = \"" + header.side + "\"\n";
  if (!header.snap_groups.empty()) {
    out += "snap_groups = [";
    for (size_t i = 0; i < header.snap_groups.size(); ++i) out += (i ? ", \"" : "\"") + header.snap_groups[i] + "\"";
    out += "]\n";
  }
  for (const MarkerPlacement& m : markers) {
    out += "\n[markers." + m.name + "]\n";
    if (!m.note.empty()) out += "# " + m.note + "\n";
    out += "position = [";
    for (int i = 0; i < 3; ++i) {
      if (i) out += ", ";
      append_number(out, m.position[i]);
    }
    out += "]\n";
  }
  write_file_atomic(path, out);
}

}  // namespace speechface::rig

#include "rig/rig_builder.h"

#include <Eigen/Dense>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

#include "core/error.h"
#include "core/object_kind.h"

namespace speechface::rig {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
  Eigen::Vector3d apply_vector(const Eigen::Vector3d& v) const { return scale * (rotation * v); }
};

// Umeyama (1991): the similarity taking `from` onto `to` in least squares.
Similarity umeyama(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  const Eigen::Vector3d mf = from.rowwise().mean(), mt = to.rowwise().mean();
  const Eigen::Matrix3Xd a = from.colwise() - mf, b = to.colwise() - mt;
  const Eigen::Matrix3d cov = b * a.transpose() / static_cast<double>(from.cols());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;  // no reflections
  Similarity s;
  s.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  const double var = a.squaredNorm() / static_cast<double>(from.cols());
  s.scale = var > 0 ? (svd.singularValues().asDiagonal() * d).trace() / var : 1.0;
  s.translation = mt - s.scale * s.rotation * mf;
  return s;
}

// Vertex adjacency of the faces in `groups`, and which vertices those faces use.
struct SkinGraph {
  std::vector<std::vector<std::pair<int, float>>> neighbours;
  std::vector<bool> in_skin;
};

SkinGraph skin_graph(const head::Mesh& mesh, const std::vector<std::string>& groups) {
  std::set<int> wanted;
  for (const std::string& g : groups)
    if (int i = mesh.group_index(g); i >= 0) wanted.insert(i);
  SkinGraph graph;
  graph.neighbours.resize(mesh.positions.size());
  graph.in_skin.assign(mesh.positions.size(), false);
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (!wanted.count(mesh.face_group[static_cast<size_t>(f)])) continue;
    const int n = offsets[f + 1] - offsets[f];
    for (int k = 0; k < n; ++k) {
      const int a = mesh.face_vertices[static_cast<size_t>(offsets[f] + k)];
      const int b = mesh.face_vertices[static_cast<size_t>(offsets[f] + (k + 1) % n)];
      const float len = (mesh.positions[static_cast<size_t>(a)] - mesh.positions[static_cast<size_t>(b)]).norm();
      graph.neighbours[static_cast<size_t>(a)].push_back({b, len});
      graph.neighbours[static_cast<size_t>(b)].push_back({a, len});
      graph.in_skin[static_cast<size_t>(a)] = graph.in_skin[static_cast<size_t>(b)] = true;
    }
  }
  return graph;
}

// The corners of `face` (none for -1).
std::vector<int> face_corners(const head::Mesh& mesh, int face) {
  if (face < 0) return {};
  const std::vector<int> offsets = mesh.face_offsets();
  return {mesh.face_vertices.begin() + offsets[face], mesh.face_vertices.begin() + offsets[face + 1]};
}

// The corners of the skin face that mirrors (x -> -x) the face with `corners`, each within
// `tolerance` of a corner's mirror image: a face, not vertex by vertex, because where the
// lips touch an upper- and a lower-lip vertex lie at one position, and only the face tells
// them apart. Empty when there is none (an asymmetric mesh: the site is found by position).
std::vector<int> mirrored_corners(const head::Mesh& mesh, const SkinGraph& graph, const std::vector<int>& corners,
                                  float tolerance = 0.25f) {
  if (corners.empty()) return {};
  std::vector<Eigen::Vector3f> mirror;
  for (int c : corners) {
    const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(c)];
    mirror.emplace_back(-p.x(), p.y(), p.z());
  }
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (offsets[f + 1] - offsets[f] != static_cast<int>(corners.size())) continue;
    std::vector<int> matched;
    for (const Eigen::Vector3f& m : mirror)
      for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
        const int v = mesh.face_vertices[static_cast<size_t>(k)];
        if (graph.in_skin[static_cast<size_t>(v)] && (mesh.positions[static_cast<size_t>(v)] - m).norm() < tolerance &&
            std::find(matched.begin(), matched.end(), v) == matched.end()) {
          matched.push_back(v);
          break;
        }
      }
    if (matched.size() == corners.size()) return matched;
  }
  return {};
}

// Where a surface point enters the vertex graph: its face's corners when they are known,
// else its few nearest skin vertices; each with its straight-line distance.
std::vector<std::pair<float, int>> entry_vertices(const head::Mesh& mesh, const SkinGraph& graph, const Eigen::Vector3f& p,
                                                  const std::vector<int>& corners) {
  std::vector<std::pair<float, int>> nearest;
  if (!corners.empty()) {
    for (int v : corners) nearest.push_back({(mesh.positions[static_cast<size_t>(v)] - p).norm(), v});
    return nearest;
  }
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (graph.in_skin[v]) nearest.push_back({(mesh.positions[v] - p).norm(), static_cast<int>(v)});
  const size_t keep = std::min<size_t>(4, nearest.size());
  std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep), nearest.end());
  nearest.resize(keep);
  return nearest;
}

// Geodesic distance (Dijkstra along cage edges) from entry vertices to every skin vertex
// within `cutoff`.
std::vector<float> geodesic_from(const head::Mesh& mesh, const SkinGraph& graph,
                                 const std::vector<std::pair<float, int>>& entries, float cutoff) {
  std::vector<float> dist(mesh.positions.size(), std::numeric_limits<float>::infinity());
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (const Item& e : entries) {
    dist[static_cast<size_t>(e.second)] = std::min(dist[static_cast<size_t>(e.second)], e.first);
    queue.push(e);
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[static_cast<size_t>(v)] || d > cutoff) continue;
    for (const auto& [u, len] : graph.neighbours[static_cast<size_t>(v)])
      if (d + len < dist[static_cast<size_t>(u)]) {
        dist[static_cast<size_t>(u)] = d + len;
        queue.push({d + len, u});
      }
  }
  return dist;
}

}  // namespace

RotationFit fit_rotation(const Eigen::Matrix3Xd& before, const Eigen::Matrix3Xd& after) {
  if (before.cols() < 3 || before.cols() != after.cols()) throw Error("fit_rotation: needs >= 3 matching points");
  const Eigen::Vector3d cb = before.rowwise().mean(), ca = after.rowwise().mean();
  const Eigen::Matrix3d h = (before.colwise() - cb) * (after.colwise() - ca).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  const Eigen::Vector3d t = ca - r * cb;

  RotationFit fit;
  fit.rms = std::sqrt(((r * before).colwise() + t - after).squaredNorm() / static_cast<double>(before.cols()));
  const Eigen::AngleAxisd aa(r);
  fit.angle = aa.angle();
  fit.axis = aa.axis();
  if (std::abs(fit.angle) < 1e-9) {
    fit.pivot = cb;
    return fit;
  }
  // Points of the axis solve (I - R) p = t minus its slide along the axis; (I - R) has
  // rank 2, so take the least-squares solution and move it next to the points.
  const Eigen::Vector3d t_perp = t - t.dot(fit.axis) * fit.axis;
  const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - r;
  Eigen::Vector3d p = m.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(t_perp);
  p += (cb - p).dot(fit.axis) * fit.axis;
  fit.pivot = p;
  return fit;
}

head::Region lip_region(const head::Mesh& cage) {
  head::Region lips;
  const int skin = cage.group_index("skin"), lining = cage.group_index("mouth");
  if (skin < 0 || lining < 0) return lips;
  const std::vector<int> offsets = cage.face_offsets();
  std::vector<char> on_skin(static_cast<size_t>(cage.vertex_count()), 0), on_lining(on_skin.size(), 0);
  for (int f = 0; f < cage.face_count(); ++f) {
    const int g = cage.face_group[static_cast<size_t>(f)];
    for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
      const size_t v = static_cast<size_t>(cage.face_vertices[static_cast<size_t>(k)]);
      if (g == skin) on_skin[v] = 1;
      if (g == lining) on_lining[v] = 1;
    }
  }
  // The wet line: where the skin turns into the lining. The vermilion is about 10 mm tall
  // above it and below at the midline (measured along the lip's roll), tapering to
  // nothing at the corners; the share fades over 3 mm at its border.
  std::vector<Eigen::Vector3f> wet;
  float corner = 0.0f;
  // Only around the mouth (the rig's origin): the lining's marking can reach into the nostrils.
  for (size_t v = 0; v < on_skin.size(); ++v)
    if (on_skin[v] && on_lining[v] && std::abs(cage.positions[v].y()) < 12.0f && cage.positions[v].z() > -20.0f) {
      wet.push_back(cage.positions[v]);
      corner = std::max(corner, std::abs(cage.positions[v].x()));
    }
  if (wet.empty() || corner <= 0.0f) return lips;
  constexpr float kUpperHeight = 10.0f, kLowerHeight = 10.0f, kFade = 3.0f;
  for (size_t v = 0; v < on_skin.size(); ++v) {
    if (!on_skin[v]) continue;
    const Eigen::Vector3f& p = cage.positions[v];
    if (std::abs(p.x()) > corner + kFade) continue;
    const Eigen::Vector3f* nearest = nullptr;
    float best = 1e30f;
    for (const Eigen::Vector3f& w : wet)
      if ((p - w).squaredNorm() < best) best = (p - w).squaredNorm(), nearest = &w;
    const float across = std::clamp(p.x() / corner, -1.0f, 1.0f);
    const float height = (p.y() >= nearest->y() ? kUpperHeight : kLowerHeight) * std::sqrt(1.0f - across * across);
    const float d = std::sqrt(best);
    const float t = std::clamp((d - (height - 0.5f * kFade)) / kFade, 0.0f, 1.0f);
    const float share = 1.0f - t * t * (3.0f - 2.0f * t);
    if (share > 0.0f) {
      lips.vertices.push_back(static_cast<int>(v));
      lips.weights.push_back(share);
    }
  }
  return lips;
}

head::Rig build_rig(const head::Mesh& cage, const std::vector<BoundMarker>& markers, const face::PcaFaceBasis& model,
              const RigBuildOptions& options, RigBuildReport* report) {
  const int n = static_cast<int>(model.marker_names.size());
  if (n * 3 != model.frame_size()) throw Error("rig build: the face model has no marker names");
  std::map<std::string, const BoundMarker*> bound;
  for (const BoundMarker& m : markers) bound[m.name] = &m;
  Eigen::Matrix3Xd model_pts(3, n), mesh_pts(3, n);
  for (int i = 0; i < n; ++i) {
    auto it = bound.find(model.marker_names[static_cast<size_t>(i)]);
    if (it == bound.end())
      throw Error("rig build: marker '" + model.marker_names[static_cast<size_t>(i)] +
                  "' of the face model has no place in the binding");
    model_pts.col(i) = model.base.segment<3>(3 * i);
    mesh_pts.col(i) = it->second->position.cast<double>();
  }
  const Similarity to_mesh = umeyama(model_pts, mesh_pts);
  if (!(to_mesh.scale > 0.0) || !std::isfinite(to_mesh.scale))
    throw Error("rig build: the bound markers cannot fix the model-to-mesh alignment (collinear?)");

  // Marker sites on the mesh: the bound ones, plus their mirror images across x = 0. A
  // mirror image enters the surface through the mirror images of its original's face
  // corners (issue 32): found by position instead, a lower-lip site of a closed mouth also
  // took upper-lip vertices, and the right half of every difference shape moved 7 % more
  // than the left (the opening's area 10 % larger on one side).
  const SkinGraph graph = skin_graph(cage, options.skin_groups);
  struct Site {
    Eigen::Vector3f position;
    int marker;
    bool mirrored;
    std::vector<int> corners;  // where it enters the surface; empty: by position
  };
  std::vector<Site> sites;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = mesh_pts.col(i).cast<float>();
    const std::vector<int> corners = face_corners(cage, bound[model.marker_names[static_cast<size_t>(i)]]->face);
    sites.push_back({p, i, false, corners});
    if (options.mirror && std::abs(p.x()) > options.midline)
      sites.push_back({{-p.x(), p.y(), p.z()}, i, true, mirrored_corners(cage, graph, corners)});
  }
  const float sigma = options.cluster_sigma, cutoff = options.cluster_cutoff * options.cluster_sigma;
  std::vector<std::vector<std::pair<float, int>>> entries;
  std::vector<std::vector<float>> geo;
  for (const Site& s : sites) {
    entries.push_back(entry_vertices(cage, graph, s.position, s.corners));
    geo.push_back(geodesic_from(cage, graph, entries.back(), cutoff));
  }
  auto kernel = [&](float d) { return d > cutoff ? 0.0 : std::exp(-static_cast<double>(d * d) / (sigma * sigma)); };
  // Interpolating weights: the Gaussian clusters are solved for coefficients so that
  // each site moves by exactly its marker's displacement where clusters overlap.
  const int ns = static_cast<int>(sites.size());
  // Site to site: through the target's own entry vertices, so the lips' two sides of a
  // closed mouth are as far apart as the way round the mouth corner.
  auto site_distance = [&](int from, int to) {
    float best = std::numeric_limits<float>::infinity();
    for (const auto& [d, v] : entries[static_cast<size_t>(to)])
      best = std::min(best, geo[static_cast<size_t>(from)][static_cast<size_t>(v)] + d);
    return best;
  };
  Eigen::MatrixXd k(ns, ns);
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b) k(a, b) = a == b ? 1.0 : kernel(site_distance(a, b));
  k = 0.5 * (k + k.transpose()).eval();
  k.diagonal().array() += 1e-6;
  const Eigen::LDLT<Eigen::MatrixXd> solver(k);

  // Lip region: vertices near the lip markers get smoothed.
  std::vector<bool> lip(cage.positions.size(), false);
  for (int s = 0; s < ns; ++s)
    if (model.marker_names[static_cast<size_t>(sites[static_cast<size_t>(s)].marker)].rfind("lip", 0) == 0)
      for (size_t v = 0; v < lip.size(); ++v) lip[v] = lip[v] || geo[static_cast<size_t>(s)][v] < 1.5f * sigma;

  head::Rig rig;
  rig.cage = cage;
  rig.components = model.num_components();
  for (int q = 0; q < rig.components; ++q) {
    rig.weight_min.push_back(static_cast<float>(model.weight_min[q]));
    rig.weight_max.push_back(static_cast<float>(model.weight_max[q]));
  }
  std::set<int> moved;
  for (int q = 0; q < rig.components; ++q)
    for (bool positive : {true, false}) {
      const Eigen::VectorXd face = model.extreme_face(q, positive);
      Eigen::MatrixXd disp(ns, 3);
      for (int s = 0; s < ns; ++s) {
        const Site& site = sites[static_cast<size_t>(s)];
        Eigen::Vector3d d = to_mesh.apply_vector(face.segment<3>(3 * site.marker) - model.base.segment<3>(3 * site.marker));
        if (site.mirrored) d.x() = -d.x();
        disp.row(s) = d.transpose();
      }
      const Eigen::MatrixXd coeff = solver.solve(disp);
      std::vector<Eigen::Vector3f> delta(cage.positions.size(), Eigen::Vector3f::Zero());
      for (size_t v = 0; v < delta.size(); ++v) {
        if (!graph.in_skin[v]) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int s = 0; s < ns; ++s) sum += kernel(geo[static_cast<size_t>(s)][v]) * coeff.row(s).transpose();
        delta[v] = sum.cast<float>();
      }
      for (int pass = 0; pass < options.lip_smoothing_passes; ++pass) {
        std::vector<Eigen::Vector3f> smoothed = delta;
        for (size_t v = 0; v < delta.size(); ++v) {
          if (!lip[v] || graph.neighbours[v].empty()) continue;
          Eigen::Vector3f mean = Eigen::Vector3f::Zero();
          for (const auto& [u, len] : graph.neighbours[v]) mean += delta[static_cast<size_t>(u)];
          smoothed[v] = 0.5f * delta[v] + 0.5f * mean / static_cast<float>(graph.neighbours[v].size());
        }
        delta.swap(smoothed);
      }
      head::Target target;
      target.component = q;
      target.positive = positive;
      for (size_t v = 0; v < delta.size(); ++v)
        if (delta[v].norm() > 1e-4f) {
          target.vertices.push_back(static_cast<int>(v));
          target.deltas.push_back(delta[v]);
          moved.insert(static_cast<int>(v));
        }
      rig.targets.push_back(std::move(target));
    }

  // Jaw: the rotation of the jaw-riding markers between the base face and each
  // component's PCA'q+ gives the axis and degrees per unit weight.
  std::vector<int> jaw_sites;
  for (int s = 0; s < ns; ++s) {
    const std::string& name = model.marker_names[static_cast<size_t>(sites[static_cast<size_t>(s)].marker)];
    if (std::find(options.jaw_markers.begin(), options.jaw_markers.end(), name) != options.jaw_markers.end())
      jaw_sites.push_back(s);
  }
  std::vector<double> jaw_degrees(static_cast<size_t>(rig.components), 0.0);
  rig.jaw.degrees_per_weight.assign(static_cast<size_t>(rig.components), 0.0f);
  if (jaw_sites.size() >= 3) {
    RotationFit best;
    int best_q = -1;
    std::vector<RotationFit> fits;
    for (int q = 0; q < rig.components; ++q) {
      const Eigen::VectorXd face = model.extreme_face(q, true);
      Eigen::Matrix3Xd before(3, static_cast<Eigen::Index>(jaw_sites.size())), after = before;
      for (size_t j = 0; j < jaw_sites.size(); ++j) {
        const Site& site = sites[static_cast<size_t>(jaw_sites[j])];
        Eigen::Vector3d d = to_mesh.apply_vector(face.segment<3>(3 * site.marker) - model.base.segment<3>(3 * site.marker));
        if (site.mirrored) d.x() = -d.x();
        before.col(static_cast<Eigen::Index>(j)) = site.position.cast<double>();
        after.col(static_cast<Eigen::Index>(j)) = site.position.cast<double>() + d;
      }
      fits.push_back(fit_rotation(before, after));
      if (best_q < 0 || std::abs(fits.back().angle) > std::abs(best.angle)) {
        best = fits.back();
        best_q = q;
      }
    }
    // One axis for the jaw: the best-determined component's, oriented so that its
    // PCA'q+ opens (moves the jaw markers down).
    Eigen::Vector3d axis = best.axis;
    const Eigen::Vector3d arm = sites[static_cast<size_t>(jaw_sites[0])].position.cast<double>() - best.pivot;
    if ((Eigen::AngleAxisd(0.1, axis) * arm - arm).y() > 0) axis = -axis;
    rig.jaw.axis = axis.cast<float>();
    rig.jaw.pivot = best.pivot.cast<float>();
    for (int q = 0; q < rig.components; ++q) {
      const RotationFit& f = fits[static_cast<size_t>(q)];
      const double signed_angle = f.angle * (f.axis.dot(axis) >= 0 ? 1.0 : -1.0);
      jaw_degrees[static_cast<size_t>(q)] = signed_angle * kRadToDeg;
      rig.jaw.degrees_per_weight[static_cast<size_t>(q)] =
          static_cast<float>(signed_angle * kRadToDeg / model.weight_max[q]);
    }
  }
  // The skin's motion is the markers' (the difference shapes already hold it); the jaw
  // turns only what markers cannot see: lower teeth and tongue, rigidly.
  std::set<int> rigid;
  for (const std::string& g : options.jaw_rigid_groups)
    if (int gi = cage.group_index(g); gi >= 0) rigid.insert(gi);
  const std::vector<int> offsets = cage.face_offsets();
  std::set<int> jaw_vertices;
  for (int f = 0; f < cage.face_count(); ++f)
    if (rigid.count(cage.face_group[static_cast<size_t>(f)]))
      for (int c = offsets[f]; c < offsets[f + 1]; ++c) jaw_vertices.insert(cage.face_vertices[static_cast<size_t>(c)]);
  for (int v : jaw_vertices) {
    rig.jaw.vertices.push_back(v);
    rig.jaw.weights.push_back(1.0f);
  }
  // The skin may take every level, the other parts three; one already modelled densely
  // (MakeHuman's teeth: ~900 faces a jaw) is smooth after one.
  std::vector<int> group_faces(cage.groups.size(), 0);
  for (int g : cage.face_group) ++group_faces[static_cast<size_t>(g)];
  for (size_t g = 0; g < cage.groups.size(); ++g) {
    const bool skin = std::find(options.skin_groups.begin(), options.skin_groups.end(), cage.groups[g]) !=
                      options.skin_groups.end();
    // Cards whose texture's alpha draws the shape (brows, lashes, hair): never refined, which
    // would only round their outline and shrink them off their texture.
    const bool card = object_kind(cage.groups[g]) == "hair";
    rig.parts.push_back({cage.groups[g], skin ? 4 : card ? 0 : group_faces[g] > 500 ? 1 : 3});
  }
  for (head::Target& t : rig.targets) head::spread_to_followers(t.vertices, t.deltas, options.followers);
  rig.lips = lip_region(cage);
  rig.validate("rig build");

  if (report) {
    report->scale = to_mesh.scale;
    double sq = 0;
    for (int i = 0; i < n; ++i) sq += (to_mesh.apply(model_pts.col(i)) - mesh_pts.col(i)).squaredNorm();
    report->alignment_rms = std::sqrt(sq / n);
    report->jaw_degrees = jaw_degrees;
    report->moved_vertices = static_cast<int>(moved.size());
  }
  return rig;
}

}  // namespace speechface::rig

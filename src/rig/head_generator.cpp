#include "rig/head_generator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.h"
#include "core/marker_layout.h"

namespace speechface::rig {

namespace {

using V3 = Eigen::Vector3d;
using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------
// The head's shape: a signed distance field (negative inside) made of smooth-blended
// ellipsoids and tapered capsules, one per anatomical part. Everything is built for the
// subject's left half (x >= 0) and evaluated at |x|, so the head is exactly symmetric.

double ellipsoid(const V3& p, const V3& centre, const V3& radii) {
  const V3 q = p - centre;
  const double k0 = q.cwiseQuotient(radii).norm();
  const double k1 = q.cwiseQuotient(radii.cwiseProduct(radii)).norm();
  if (k1 == 0.0) return -radii.minCoeff();
  return k0 * (k0 - 1.0) / k1;  // a good bound near the surface, exact on it
}

double capsule(const V3& p, const V3& a, const V3& b, double ra, double rb) {
  const V3 pa = p - a, ba = b - a;
  const double h = std::clamp(pa.dot(ba) / ba.dot(ba), 0.0, 1.0);
  return (pa - ba * h).norm() - (ra + (rb - ra) * h);
}

// Polynomial smooth minimum: blends two shapes over a fillet of width k.
double smooth_union(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}
double smooth_subtract(double a, double cut, double k) { return -smooth_union(-a, cut, k); }

// The lips follow the dental arch: bend z back by x^2 / kArchBend before evaluating them.
constexpr double kArchBend = 46.0;
V3 unbend(const V3& p) { return V3(p.x(), p.y(), p.z() + p.x() * p.x() / kArchBend); }

struct Landmarks {
  V3 eye_centre{32.0, 62.0, -26.0};
  double eye_radius = 12.0;
};
const Landmarks kLand;
constexpr double kNeckAxisZ = 95.0;  // the neck's axis is at z = -95

double head_sdf(const V3& world) {
  const V3 p(std::abs(world.x()), world.y(), world.z());
  // Skull (a boxier dome from two ellipsoids), face mass, jaw and neck.
  double d = ellipsoid(p, V3(0, 88, -100), V3(74, 86, 95));                      // cranium
  d = smooth_union(d, ellipsoid(p, V3(0, 112, -108), V3(69, 60, 82)), 20.0);      // parietal dome
  d = smooth_union(d, ellipsoid(p, V3(0, 44, -60), V3(60, 58, 56)), 14.0);        // midface
  d = smooth_union(d, ellipsoid(p, V3(0, -8, -58), V3(50, 44, 50)), 16.0);        // lower face and jaw
  d = smooth_union(d, ellipsoid(p, V3(30, 16, -46), V3(28, 30, 30)), 18.0);      // cheeks
  d = smooth_union(d, ellipsoid(p, V3(0, 2, -33), V3(35, 28, 32)), 10.0);         // muzzle over the teeth
  d = smooth_union(d, ellipsoid(p, V3(0, -41, -17), V3(19, 14, 12)), 12.0);       // chin
  d = smooth_union(d, capsule(p, V3(46, -22, -80), V3(17, -44, -22), 7.0, 7.5), 14.0);  // jaw line
  {
    // Neck: an elliptic cylinder below the head, blended into jaw and skull.
    const double top = -20.0, bottom = -230.0;
    const double beyond = p.y() > top ? p.y() - top : (p.y() < bottom ? p.y() - bottom : 0.0);
    const V3 q(p.x() / 50.0, beyond / 50.0, (p.z() + kNeckAxisZ) / 52.0);
    const double neck = (q.norm() - 1.0) * 50.0;
    d = smooth_union(d, neck, 16.0);
  }
  // Cheekbones and zygomatic arches.
  d = smooth_union(d, ellipsoid(p, V3(40, 40, -24), V3(17, 11, 13)), 14.0);
  d = smooth_union(d, capsule(p, V3(52, 42, -34), V3(67, 46, -84), 6.0, 5.0), 12.0);
  // Brow ridge.
  d = smooth_union(d, capsule(p, V3(8, 80, -4), V3(46, 79, -22), 6.0, 5.0), 8.0);
  // Eye sockets, the lids over the eyeball, and the lid opening (the eyeball shows there).
  d = smooth_subtract(d, ellipsoid(p, V3(32, 63, -8), V3(15, 11.5, 12)), 6.0);
  d = smooth_union(d, (p - kLand.eye_centre).norm() - (kLand.eye_radius + 1.5), 2.5);
  d = smooth_subtract(d, ellipsoid(p, V3(32, 61.8, -12), V3(17.0, 5.4, 14)), 1.2);
  // Nose: bridge, tip, alae; nostrils under the tip.
  d = smooth_union(d, capsule(p, V3(0, 74, -9), V3(0, 40, 11), 5.0, 7.5), 5.0);
  d = smooth_union(d, (p - V3(0, 32, 13)).norm() - 8.5, 5.0);
  d = smooth_union(d, ellipsoid(p, V3(12, 27, 1), V3(6, 5.5, 6.5)), 6.0);
  d = smooth_subtract(d, ellipsoid(p, V3(5.0, 23.0, 9.0), V3(2.4, 1.6, 3.5)), 1.5);
  // Lips: two tubes along the arch that meet on the mouth line (y = 0).
  const V3 u = unbend(p);
  d = smooth_union(d, ellipsoid(u, V3(0, 4.9, -2.2), V3(25, 5.4, 7.5)), 2.0);     // upper
  d = smooth_union(d, ellipsoid(u, V3(0, -6.1, -3.6), V3(23, 6.5, 8.0)), 2.0);    // lower
  return d;
}

// The point where the ray from `origin` along unit `dir` leaves the head for the last time
// (so overhangs never fold the surface back).
V3 cast(const V3& origin, const V3& dir) {
  constexpr double kFar = 340.0, kStep = 0.5;
  double outside = kFar;
  if (head_sdf(origin + dir * outside) <= 0.0) throw Error("head generator: ray starts inside the head");
  double inside = outside;
  while (inside > 0.0) {
    inside -= kStep;
    if (head_sdf(origin + dir * inside) < 0.0) break;
    outside = inside;
  }
  if (inside <= 0.0) throw Error("head generator: a ray from the centre missed the head");
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (inside + outside);
    (head_sdf(origin + dir * mid) < 0.0 ? inside : outside) = mid;
  }
  return origin + dir * (0.5 * (inside + outside));
}

// ---------------------------------------------------------------------------------------
// The sphere's parameterisation. Directions from the centre C are charted stereographically
// around the mouth direction m; a Moebius map sends the neck direction n to infinity, and
// the Joukowski map turns circles |zeta| = rho into confocal ellipses whose foci are the
// mouth corners. So ring rho = 1 is the closed mouth line itself (upper and lower lip
// vertices on the same rays), rings grow as lip contours around it and close in on the
// neck; the grid is conformal, so its quads are nearly square everywhere.
const V3 kCentre(0.0, 25.0, -72.0);
const V3 kMouth(0.0, 0.0, 0.0);

struct Chart {
  V3 m, ex, ey;
  Complex w_neck;
  double scale = 0.2;  // chart half-width of the mouth line

  Chart() {
    m = (kMouth - kCentre).normalized();
    ex = V3(1, 0, 0);
    ey = m.cross(ex).normalized() * -1.0;  // up-ish, with ex x ey = m
    if (ex.cross(ey).dot(m) < 0) ey = -ey;
    const V3 n = V3(0.0, -1.0, -0.25).normalized();
    const double theta = std::acos(std::clamp(n.dot(m), -1.0, 1.0));
    const V3 t = n - m * n.dot(m);
    w_neck = std::polar(std::tan(theta / 2.0), std::atan2(t.dot(ey), t.dot(ex)));
  }
  V3 direction(double rho, double phi) const {
    const Complex zeta = std::polar(rho, phi);
    const Complex z = scale * 0.5 * (zeta + 1.0 / zeta);
    const Complex w = z / (1.0 + z / w_neck);
    const double theta = 2.0 * std::atan(std::abs(w));
    const double psi = std::arg(w);
    return (m * std::cos(theta) + (ex * std::cos(psi) + ey * std::sin(psi)) * std::sin(theta)).normalized();
  }
};

// ---------------------------------------------------------------------------------------
// head::Mesh assembly helpers.
struct Builder {
  head::Mesh mesh;
  int add_vertex(const V3& p) {
    // Rounded to 1/1024 mm so the file does not carry the last bits of libm's answers.
    const auto r = [](double v) { return static_cast<float>(std::round(v * 1024.0) / 1024.0); };
    mesh.positions.emplace_back(r(p.x()), r(p.y()), r(p.z()));
    return mesh.vertex_count() - 1;
  }
  int add_uv(double u, double v) {
    const auto r = [](double t) { return static_cast<float>(std::round(t * 65536.0) / 65536.0); };
    mesh.uvs.emplace_back(r(u), r(v));
    return static_cast<int>(mesh.uvs.size()) - 1;
  }
  void begin_group(const std::string& name) { mesh.groups.push_back(name); }
  void add_face(std::initializer_list<int> vertices, std::initializer_list<int> uvs) {
    mesh.face_sizes.push_back(static_cast<int>(vertices.size()));
    mesh.face_vertices.insert(mesh.face_vertices.end(), vertices);
    mesh.face_uvs.insert(mesh.face_uvs.end(), uvs);
    mesh.face_group.push_back(static_cast<int>(mesh.groups.size()) - 1);
  }
};

// A closed all-quad ball: a cube with n x n quads per side projected onto a sphere, then
// scaled to `radii`. UVs: a front projection (no seams).
void add_ball(Builder& b, const std::string& group, const V3& centre, const V3& radii, int n) {
  b.begin_group(group);
  const int first = b.mesh.vertex_count();
  std::vector<V3> unit;
  std::vector<int> index((n + 1) * (n + 1) * (n + 1), -1);
  const auto id = [n](int i, int j, int k) { return (i * (n + 1) + j) * (n + 1) + k; };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        if (i != 0 && i != n && j != 0 && j != n && k != 0 && k != n) continue;
        const V3 c(2.0 * i / n - 1.0, 2.0 * j / n - 1.0, 2.0 * k / n - 1.0);
        const V3 s = c.normalized();
        index[static_cast<size_t>(id(i, j, k))] = b.add_vertex(centre + s.cwiseProduct(radii));
        b.add_uv(0.5 + 0.5 * s.x(), 0.5 + 0.5 * s.y());
        unit.push_back(s);
      }
  const int uv_first = static_cast<int>(b.mesh.uvs.size()) - (b.mesh.vertex_count() - first);
  const auto quad = [&](int a, int c, int d, int e) {
    b.add_face({a, c, d, e}, {a - first + uv_first, c - first + uv_first, d - first + uv_first,
                              e - first + uv_first});
  };
  const auto at = [&](int i, int j, int k) { return index[static_cast<size_t>(id(i, j, k))]; };
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v) {
      // Each side of the cube, counter-clockwise seen from outside.
      quad(at(n, u, v), at(n, u + 1, v), at(n, u + 1, v + 1), at(n, u, v + 1));      // +x
      quad(at(0, u, v), at(0, u, v + 1), at(0, u + 1, v + 1), at(0, u + 1, v));      // -x
      quad(at(u, n, v), at(u, n, v + 1), at(u + 1, n, v + 1), at(u + 1, n, v));      // +y
      quad(at(u, 0, v), at(u + 1, 0, v), at(u + 1, 0, v + 1), at(u, 0, v + 1));      // -y
      quad(at(u, v, n), at(u + 1, v, n), at(u + 1, v + 1, n), at(u, v + 1, n));      // +z
      quad(at(u, v, 0), at(u, v + 1, 0), at(u + 1, v + 1, 0), at(u + 1, v, 0));      // -z
    }
}

// A box given by its 8 corners (bit 0: +t, bit 1: +up, bit 2: +outward), as 6 quads.
void add_box(Builder& b, const std::array<V3, 8>& c) {
  int v[8];
  int t[8];
  for (int i = 0; i < 8; ++i) {
    v[i] = b.add_vertex(c[static_cast<size_t>(i)]);
    t[i] = b.add_uv((i & 1) ? 1.0 : 0.0, (i & 2) ? 1.0 : 0.0);
  }
  const auto quad = [&](int a, int c1, int d, int e) { b.add_face({v[a], v[c1], v[d], v[e]}, {t[a], t[c1], t[d], t[e]}); };
  // Frame (t, up, out) is right-handed when t runs to the subject's left on the front.
  quad(0, 2, 3, 1);  // -out (inner side)
  quad(4, 5, 7, 6);  // +out
  quad(0, 1, 5, 4);  // -up
  quad(2, 6, 7, 3);  // +up
  quad(0, 4, 6, 2);  // -t
  quad(1, 3, 7, 5);  // +t
}

// A dental arch of blocks: tooth widths from the midline back, along z = front - x^2/bend.
void add_teeth(Builder& b, const std::string& group, double front_z, double bend, double edge_y,
               double height_sign, double scale) {
  b.begin_group(group);
  struct Tooth { double width, depth, height; };
  // Incisors, canine, premolars, molars (mm: mesiodistal width, labio-lingual depth, crown).
  const Tooth teeth[] = {{8.5, 7.0, 10.0}, {6.5, 6.5, 9.0}, {7.5, 8.0, 9.5}, {7.0, 8.5, 8.0},
                         {6.5, 8.5, 7.5},  {10.0, 10.5, 7.0}, {9.0, 10.0, 6.5}};
  const auto arch = [&](double x) { return V3(x, edge_y, front_z - x * x / bend); };
  const auto arc_to_x = [&](double s) {  // x at arc length s from the midline
    double x = 0.0, walked = 0.0;
    const double dx = 0.01;
    while (walked < s) {
      const double slope = 2.0 * x / bend;
      walked += dx * std::sqrt(1.0 + slope * slope);
      x += dx;
    }
    return x;
  };
  for (double side : {1.0, -1.0}) {
    double s = 0.0;
    for (const Tooth& tooth : teeth) {
      const double gap = 0.35;
      const double x0 = arc_to_x(s + gap), x1 = arc_to_x(s + tooth.width * scale - gap);
      s += tooth.width * scale;
      const V3 a = arch(x0), c = arch(x1);
      V3 tangent = c - a;
      tangent.normalize();
      const V3 up(0, 1, 0);
      const V3 out = tangent.cross(up).normalized();  // away from the tongue, towards the lips
      std::array<V3, 8> corners;
      for (int i = 0; i < 8; ++i) {
        const V3 along = (i & 1) ? c : a;
        const double h = (i & 2) ? tooth.height * scale : 0.0;
        const double o = ((i & 4) ? 0.5 : -0.5) * tooth.depth * scale;
        corners[static_cast<size_t>(i)] = along + up * (h * height_sign) + out * o;
      }
      // Mirror sides and upside-down lower teeth flip the box; swap to keep it outward.
      if (side < 0) for (V3& p : corners) p.x() = -p.x();
      const bool flipped = (side < 0) != (height_sign < 0);
      if (flipped)
        for (int i = 0; i < 8; i += 2) std::swap(corners[static_cast<size_t>(i)], corners[static_cast<size_t>(i + 1)]);
      add_box(b, corners);
    }
  }
}

}  // namespace

namespace {

using Rings = std::vector<std::vector<V3>>;

// The rays of a ring that are computed: the subject's left half and the two midline ones.
// The right half mirrors them exactly (vertex j and M/2 - j are mirror images).
bool computed_ray(int j, int M, double step) {
  const bool midline = (j == M / 4 || j == 3 * M / 4);
  return midline || std::cos(j * step) >= 0.0;
}
bool midline_ray(int j, int M) { return j == M / 4 || j == 3 * M / 4; }

void mirror_left_half(std::vector<V3>& ring, int M, double step) {
  const int half = M / 2;
  for (int j = 0; j < M; ++j) {
    if (computed_ray(j, M, step)) continue;
    const V3& src = ring[static_cast<size_t>((half - j + M) % M)];
    ring[static_cast<size_t>(j)] = V3(-src.x(), src.y(), src.z());
  }
}

// The chart scaled so the mouth corners end up 50 mm apart (bisection).
Chart chart_for_mouth_width() {
  Chart chart;
  double lo = 0.05, hi = 0.8;
  for (int i = 0; i < 30; ++i) {
    chart.scale = 0.5 * (lo + hi);
    const V3 corner = cast(kCentre, chart.direction(1.0, 0.0));
    (2.0 * corner.x() < 50.0 ? lo : hi) = chart.scale;
  }
  return chart;
}

constexpr double kNeckStart = -95.0, kNeckCut = -145.0;

// Outer rings: k = 0 is the mouth line, rings grow until one lies on the neck below the jaw.
Rings outer_rings(const Chart& chart, int M, double step) {
  Rings outer;
  for (int k = 0;; ++k) {
    const double rho = std::exp(k * step);
    std::vector<V3> ring(static_cast<size_t>(M));
    for (int j = 0; j < M; ++j) {
      if (!computed_ray(j, M, step)) continue;
      V3 p = cast(kCentre, chart.direction(rho, j * step));
      if (midline_ray(j, M)) p.x() = 0.0;
      ring[static_cast<size_t>(j)] = p;
    }
    mirror_left_half(ring, M, step);
    outer.push_back(std::move(ring));
    double highest = -1e9;
    for (const V3& p : outer.back()) highest = std::max(highest, p.y());
    if (highest < kNeckStart) break;
    if (k > 400) throw Error("head generator: the rings never reached the neck");
  }
  return outer;
}

// The neck: rays from the centre meet the neck cylinder at grazing angles, so below the
// jaw each meridian is re-spaced evenly down to a flat cut, each vertex on the neck
// surface straight out from the neck's axis.
void even_out_neck(Rings& outer, int M) {
  const int last = static_cast<int>(outer.size()) - 1;
  for (int j = 0; j < M; ++j) {
    int k0 = last;
    while (k0 > 0 && outer[static_cast<size_t>(k0 - 1)][static_cast<size_t>(j)].y() < kNeckStart) --k0;
    if (k0 >= last) continue;
    const double y0 = outer[static_cast<size_t>(k0)][static_cast<size_t>(j)].y();
    for (int k = k0 + 1; k <= last; ++k) {
      V3& p = outer[static_cast<size_t>(k)][static_cast<size_t>(j)];
      const double t = static_cast<double>(k - k0) / (last - k0);
      const double y = y0 + (kNeckCut - y0) * t;
      const V3 axis(0.0, y, -kNeckAxisZ);
      V3 out(p.x(), 0.0, p.z() + kNeckAxisZ);
      if (out.norm() < 1e-9) out = V3(0, 0, 1);
      p = cast(axis, out.normalized());
      p.y() = y;
    }
  }
}

// p moved onto the head's surface along the field's gradient (Newton steps).
V3 project_to_surface(V3 p) {
  for (int i = 0; i < 6; ++i) {
    const double h = 0.05, d = head_sdf(p);
    const V3 g((head_sdf(p + V3(h, 0, 0)) - head_sdf(p - V3(h, 0, 0))) / (2 * h),
               (head_sdf(p + V3(0, h, 0)) - head_sdf(p - V3(0, h, 0))) / (2 * h),
               (head_sdf(p + V3(0, 0, h)) - head_sdf(p - V3(0, 0, h))) / (2 * h));
    if (g.squaredNorm() < 1e-12) break;
    p -= g * (d / g.squaredNorm());
  }
  return p;
}

// Relax: rays from one centre sample the surface unevenly where it turns away from them
// (under the chin, beside the nose). Each pass moves every free vertex halfway to the
// average of its four grid neighbours, then back onto the surface. The mouth line, the lip
// rows next to it and the neck cut stay where they are.
void relax_rings(Rings& outer, int M, double step) {
  constexpr int kRelaxPasses = 6;
  const int last = static_cast<int>(outer.size()) - 1;
  for (int pass = 0; pass < kRelaxPasses; ++pass) {
    Rings next = outer;
    for (int k = 3; k < last; ++k)
      for (int j = 0; j < M; ++j) {
        if (!computed_ray(j, M, step)) continue;
        const V3& c = outer[static_cast<size_t>(k)][static_cast<size_t>(j)];
        if (c.y() < kNeckStart) continue;  // the neck is already even
        const V3 average = (outer[static_cast<size_t>(k - 1)][static_cast<size_t>(j)] +
                            outer[static_cast<size_t>(k + 1)][static_cast<size_t>(j)] +
                            outer[static_cast<size_t>(k)][static_cast<size_t>((j + 1) % M)] +
                            outer[static_cast<size_t>(k)][static_cast<size_t>((j + M - 1) % M)]) / 4.0;
        V3 p = project_to_surface(c + (average - c) * 0.5);
        if (midline_ray(j, M)) p.x() = 0.0;
        next[static_cast<size_t>(k)][static_cast<size_t>(j)] = p;
      }
    for (auto& ring : next) mirror_left_half(ring, M, step);
    outer = std::move(next);
  }
}

// Inner rings, from the deepest outward: the oral cavity closing to the pole behind the
// teeth, then the lips' inner faces and their pressed inner edge next to the mouth line.
Rings mouth_rings(const std::vector<V3>& line, int M, double step) {
  struct CavityRing { double half_width, half_height, centre_y, z, arch; };
  const CavityRing cavity[] = {
      {24.0, 15.0, 3.0, -10.0, 1.0 / 40.0},
      {31.0, 20.0, 1.0, -27.0, 1.0 / 60.0},
      {31.0, 22.0, 1.0, -50.0, 1.0 / 100.0},
      {26.0, 16.0, 1.0, -67.0, 0.0},
      {12.0, 8.0, 1.0, -77.0, 0.0},
  };
  Rings rings;
  for (int c = static_cast<int>(std::size(cavity)) - 1; c >= 0; --c) {
    const CavityRing& r = cavity[c];
    std::vector<V3> ring(static_cast<size_t>(M));
    for (int j = 0; j < M; ++j) {
      const double phi = j * step;
      const double x = r.half_width * std::cos(phi);
      ring[static_cast<size_t>(j)] = V3(x, r.centre_y + r.half_height * std::sin(phi), r.z - r.arch * x * x);
    }
    rings.push_back(std::move(ring));
  }
  std::vector<V3> open(static_cast<size_t>(M)), pressed(static_cast<size_t>(M));
  for (int j = 0; j < M; ++j) {
    const V3& p = line[static_cast<size_t>(j)];
    const double s = std::sin(j * step);
    pressed[static_cast<size_t>(j)] = V3(p.x() * 0.96, p.y(), p.z() - 3.0);
    open[static_cast<size_t>(j)] = V3(p.x() * 0.9, p.y() + 3.5 * s, p.z() - 7.0);
  }
  rings.push_back(std::move(open));
  rings.push_back(std::move(pressed));
  return rings;
}

// The skin: a pole deep in the mouth, then the rings row-major as quads. UVs: u around the
// mouth with the seam on the lower midline (chin, throat), v by ring. Records the mouth line
// (ring `line_ring`) in `head`.
void add_skin(Builder& b, const Rings& rings, int line_ring, int M, GeneratedHead& head) {
  b.begin_group("skin");
  const int half = M / 2;
  const int pole = b.add_vertex(V3(0.0, 1.0, -80.0));
  const int ring_count = static_cast<int>(rings.size());
  std::vector<int> first(static_cast<size_t>(ring_count));
  for (int r = 0; r < ring_count; ++r) {
    first[static_cast<size_t>(r)] = b.mesh.vertex_count();
    for (const V3& p : rings[static_cast<size_t>(r)]) b.add_vertex(p);
  }
  const auto vid = [&](int r, int j) { return first[static_cast<size_t>(r)] + (j % M); };
  const int seam = 3 * M / 4;
  std::vector<int> uv_first(static_cast<size_t>(ring_count));
  for (int r = 0; r < ring_count; ++r) {
    uv_first[static_cast<size_t>(r)] = static_cast<int>(b.mesh.uvs.size());
    for (int i = 0; i <= M; ++i) b.add_uv(static_cast<double>(i) / M, (r + 1.0) / ring_count);
  }
  const int pole_uv = b.add_uv(0.5, 0.0);
  const auto uid_edge = [&](int r, int j, int next) {  // the seam column closes at u = 1
    const int i = ((j - seam) % M + M) % M;
    const int i_next = ((next - seam) % M + M) % M;
    return std::pair(uv_first[static_cast<size_t>(r)] + i, uv_first[static_cast<size_t>(r)] + (i_next == 0 ? M : i_next));
  };
  // The pole: M/2 quads fanned around it, each spanning two ring edges.
  for (int j = 0; j < M; j += 2) {
    const auto [u0, u1] = uid_edge(0, j, j + 1);
    const int u2 = uid_edge(0, j + 1, j + 2).second;
    b.add_face({pole, vid(0, j), vid(0, j + 1), vid(0, j + 2)}, {pole_uv, u0, u1, u2});
  }
  for (int r = 0; r + 1 < ring_count; ++r)
    for (int j = 0; j < M; ++j) {
      const auto [a0, a1] = uid_edge(r, j, j + 1);
      const auto [b0, b1] = uid_edge(r + 1, j, j + 1);
      b.add_face({vid(r, j), vid(r + 1, j), vid(r + 1, j + 1), vid(r, j + 1)}, {a0, b0, b1, a1});
    }
  head.mouth_corner_left = vid(line_ring, 0);
  head.mouth_corner_right = vid(line_ring, half);
  for (int j = 1; j < half; ++j) head.mouth_line.emplace_back(vid(line_ring, j), vid(line_ring, M - j));
}

void add_eyes_teeth_palate_tongue(Builder& b) {
  add_ball(b, "eye_left", kLand.eye_centre, V3::Constant(kLand.eye_radius), 6);
  add_ball(b, "eye_right", V3(-kLand.eye_centre.x(), kLand.eye_centre.y(), kLand.eye_centre.z()),
           V3::Constant(kLand.eye_radius), 6);
  add_teeth(b, "teeth_upper", -15.0, 16.0, 0.8, 1.0, 1.0);
  add_teeth(b, "teeth_lower", -17.5, 15.0, -0.8, -1.0, 0.96);
  add_ball(b, "palate", V3(0.0, 12.0, -42.0), V3(18.0, 4.0, 23.0), 4);
  add_ball(b, "tongue", V3(0.0, -6.5, -47.0), V3(20.0, 8.0, 25.0), 5);
}

// The paper's marker layout on the skin (group 0), face markers on the subject's left half.
void place_markers(GeneratedHead& head) {
  // The paper's marker layout, face markers on the subject's left half (+x): each is the
  // point of the head's surface seen from the centre in the direction of an anatomical
  // target, then snapped onto the control cage (where rigging reads it).
  struct Target { std::string name; V3 aim; std::string note; };
  std::vector<Target> targets = {
      {"lip_upper", V3(0, 4.5, 5), "upper lip, midline, on the vermilion"},
      {"lip_lower", V3(0, -6, 4), "lower lip, midline, on the vermilion"},
      {"lip_corner", V3(), "left mouth corner (commissure)"},
      {"lip_upper_side", V3(12, 4.2, 2), "upper lip, halfway to the left corner"},
      {"lip_lower_side", V3(11, -5.5, 1.5), "lower lip, halfway to the left corner"},
      {"head_1", V3(0, 132, -10), "forehead top, midline (rigid)"},
      {"head_2", V3(64, 84, -40), "left temple (rigid)"},
      {"head_3", V3(-64, 84, -40), "right temple (rigid)"},
      {"head_4", V3(0, 72, 0), "nose bridge between the eyes (nasion, rigid)"},
  };
  // Cheeks and forehead where the corpus layout puts them (core/marker_layout.h), from the
  // mouth at this head's origin, so a model trained on a generated corpus aligns with it.
  std::vector<Target> sites;
  for (const MarkerSite& site : cheek_and_forehead_sites())
    sites.push_back({site.name, V3(site.from_stomion[0], site.from_stomion[1], site.from_stomion[2]), site.where});
  targets.insert(targets.begin() + 5, sites.begin(), sites.end());
  const int skin[] = {0};
  for (const Target& t : targets) {
    const std::string& name = t.name;
    V3 point = name == "lip_corner" ? head.mesh.positions[static_cast<size_t>(head.mouth_corner_left)].cast<double>()
                                    : cast(kCentre, (t.aim - kCentre).normalized());
    const MarkerBinding snapped = nearest_surface_point(head.mesh, point.cast<float>(), skin);
    head.markers.push_back({name, snapped.position, t.note});
  }
}

}  // namespace

GeneratedHead generate_head(const HeadOptions& options) {
  const int M = options.meridians;
  if (M < 16 || M % 4 != 0)
    throw Error("head generator: meridians must be a multiple of 4 and at least 16, not " + std::to_string(M));
  const double step = 2.0 * kPi / M;  // in log rho: square quads
  const Chart chart = chart_for_mouth_width();
  Rings outer = outer_rings(chart, M, step);
  even_out_neck(outer, M);
  relax_rings(outer, M, step);
  // Close the mouth: the lips on the mouth line press together, 0.2 mm either side.
  std::vector<V3>& line = outer[0];
  for (int j = 1; j < M; ++j) {
    if (j == M / 2) continue;
    line[static_cast<size_t>(j)].y() += (j < M / 2) ? 0.2 : -0.2;
  }
  Rings rings = mouth_rings(line, M, step);
  const int line_ring = static_cast<int>(rings.size());
  for (auto& ring : outer) rings.push_back(std::move(ring));

  GeneratedHead head;
  Builder b;
  add_skin(b, rings, line_ring, M, head);
  add_eyes_teeth_palate_tongue(b);
  head.mesh = std::move(b.mesh);
  place_markers(head);
  return head;
}

void write_head(const GeneratedHead& head, const std::filesystem::path& folder, const std::string& binding_comment) {
  std::filesystem::create_directories(folder);
  head::write_obj(folder / "head.obj", head.mesh);
  BindingHeader header;
  header.comment = !binding_comment.empty()
                       ? binding_comment
                       : "Marker binding of the default head (head.obj), written by `speechface head make`.\n"
                         "The paper's layout: 14 face markers on the subject's left half (+x), mirrored to the\n"
                         "right by symmetry (x -> -x), and 4 head markers on rigid parts. Positions in mm in\n"
                         "head.obj's frame, on the control cage's skin surface. Format: docs/head-model.md.";
  header.units = "mm";
  header.side = "left";
  header.snap_groups = {"skin"};
  write_binding(folder / "binding.toml", header, head.markers);
  if (!head.shapes.empty()) head::write_shapes(folder / "shapes.json", head.shapes);
  if (!head.followers.empty()) head::write_followers(folder / "followers.json", head.followers);
}

}  // namespace speechface::rig

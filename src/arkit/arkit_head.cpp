#include "arkit/arkit_head.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "core/error.h"
#include "core/marker_layout.h"
#include "core/shape_names.h"
#include "head/head_geometry.h"

namespace speechface::arkit {
namespace fs = std::filesystem;

namespace {

int index_of(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// The shapes the solve fits: the mouth, jaw (but jawOpen, which follows the jaw angle),
// cheeks and nose. Eyes and brows come from their own channels; the tongue is not in the
// method's face.
bool solved_by_fit(const std::string& name) {
  if (name == "jawOpen" || name == "tongueOut") return false;
  return name.rfind("mouth", 0) == 0 || name.rfind("jaw", 0) == 0 || name.rfind("cheek", 0) == 0 ||
         name.rfind("nose", 0) == 0;
}

// Left/right pairs the symmetry prior ties. mouthLeft/Right and jawLeft/Right are not: they
// are opposite motions of the whole mouth, not the two halves of one.
bool tied_by_symmetry(const std::string& name) {
  return name != "mouthLeft" && name != "mouthRight" && name != "jawLeft" && name != "jawRight";
}

// The rotation (radians, about `axis` through `centre`) that best explains a shape's deltas
// on `vertices` with weights: small-angle least squares, delta ~ a * axis x (p - centre).
float rotation_of(const head::Shape& shape, const std::vector<Eigen::Vector3f>& positions,
                  const std::map<int, float>& weight, const Eigen::Vector3f& centre, const Eigen::Vector3f& axis) {
  double num = 0.0, den = 0.0;
  for (size_t k = 0; k < shape.vertices.size(); ++k) {
    const auto w = weight.find(shape.vertices[k]);
    if (w == weight.end()) continue;
    const Eigen::Vector3f u = axis.cross(positions[static_cast<size_t>(shape.vertices[k])] - centre);
    num += w->second * u.dot(shape.deltas[k]);
    den += w->second * u.squaredNorm();
  }
  return den > 0.0 ? static_cast<float>(num / den) : 0.0f;
}

std::vector<int> group_vertices(const head::Mesh& mesh, const std::string& group) {
  const int g = mesh.group_index(group);
  std::set<int> vs;
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == g)
      for (int k = offsets[f]; k < offsets[f + 1]; ++k) vs.insert(mesh.face_vertices[static_cast<size_t>(k)]);
  return {vs.begin(), vs.end()};
}

// The jaw angle of a frame: its own, or (animations without a jaw track) the rig's degrees
// per weight, as the renderer does.
double jaw_radians_of(const head::Rig& rig, const scene::FaceState& face, bool has_jaw) {
  return has_jaw ? face.jaw_radians : head::jaw_radians_from_weights(rig.jaw.degrees_per_weight, face.weights);
}

int index_of_marker(const ArkitHead& head, const std::string& name) {
  for (size_t i = 0; i < head.markers.size(); ++i)
    if (head.markers[i].name == name) return static_cast<int>(i);
  return -1;
}

// The lips may part on the ARKit face only as far as they part on the method's. ARKit's
// lip-parting shapes (mouthLowerDown, mouthUpperUp, mouthFunnel ...: whichever part the default
// head's lip markers, measured here) open any ARKit rig's lips by their definition, while on
// the default head a combination of them can also stand for the skin around closed lips (the
// method's jaw closing past rest); on another sculptor's rig that combination opens the
// mouth. So each such shape's weight per frame is bounded by the method's lip opening above
// rest over the opening the shape makes alone: closed lips, no lip-parting shape.
// The lip markers' gap in `positions`, mm; -1 when the head has no lip markers.
double lip_marker_gap(const ArkitHead& head, const std::vector<Eigen::Vector3f>& positions) {
  // Measured at the lip markers, where the method's face is trained (measured at the lips'
  // middle vertices instead, the default head re-made from its own weights followed the
  // method's lip opening at r 0.887 instead of 0.980 on the component sweep).
  const int upper = index_of_marker(head, "lip_upper"), lower = index_of_marker(head, "lip_lower");
  if (upper < 0 || lower < 0) return -1.0;
  return (marker_position(head.markers[static_cast<size_t>(upper)], positions) -
          marker_position(head.markers[static_cast<size_t>(lower)], positions)).norm();
}

// How far each of `shapes` parts the lip middles of `driven` (head::lip_middles of its
// mouthClose; the 3-D distance, as a user sees a gap), by the shape of the same ARKit name
// in any spelling; 0 for a shape the rig lacks or that closes its lips, all 0 for a rig
// without mouthClose.
std::vector<double> parting_on(const head::Rig& driven, const std::vector<const head::Shape*>& shapes) {
  std::vector<double> parting(shapes.size(), 0.0);
  const auto [upper, lower] = head::lip_middles(driven.shapes);
  if (upper < 0 || lower < 0) return parting;
  std::map<std::string, const head::Shape*> by_name;
  for (const head::Shape& s : driven.shapes)
    if (const auto name = canonical_shape_name(s.name)) by_name[*name] = &s;
  const std::vector<Eigen::Vector3f>& rest = driven.cage.positions;
  const Eigen::Vector3f gap = rest[static_cast<size_t>(upper)] - rest[static_cast<size_t>(lower)];
  for (size_t s = 0; s < shapes.size(); ++s) {
    const auto it = by_name.find(shapes[s]->name);
    if (it == by_name.end()) continue;
    Eigen::Vector3f moved = gap;
    for (size_t k = 0; k < it->second->vertices.size(); ++k) {
      if (it->second->vertices[k] == upper) moved += it->second->deltas[k];
      if (it->second->vertices[k] == lower) moved -= it->second->deltas[k];
    }
    parting[s] = std::max(0.0, static_cast<double>(moved.norm() - gap.norm()));
  }
  return parting;
}

// `openings`: the method's lip opening above rest per frame (mm, >= 0). `driven`: the rig the
// weights will drive, when known: a shape is bounded by the opening it makes there too (a
// shape that leaves the default head's lips together may part another sculptor's: Face
// Cap's mouthRollUpper lifts its upper lip's middle off the lower one).
Eigen::MatrixXd lip_opening_bounds(const ArkitHead& head, const std::vector<const head::Shape*>& shapes,
                                   const std::vector<double>& openings, const head::Rig* driven) {
  Eigen::MatrixXd bound = Eigen::MatrixXd::Ones(static_cast<long>(shapes.size()), static_cast<long>(openings.size()));
  const std::vector<Eigen::Vector3f>& rest = head.rig.cage.positions;
  const double rest_gap = lip_marker_gap(head, rest);
  if (rest_gap < 0) return bound;
  std::vector<double> parting(shapes.size());
  for (size_t s = 0; s < shapes.size(); ++s) {
    std::vector<Eigen::Vector3f> p = rest;
    for (size_t k = 0; k < shapes[s]->vertices.size(); ++k) p[static_cast<size_t>(shapes[s]->vertices[k])] += shapes[s]->deltas[k];
    parting[s] = lip_marker_gap(head, p) - rest_gap;
  }
  const std::vector<double> driven_parting = driven ? parting_on(*driven, shapes) : std::vector<double>(shapes.size(), 0.0);
  for (size_t t = 0; t < openings.size(); ++t)
    for (size_t s = 0; s < shapes.size(); ++s)
      for (const double p : {parting[s], driven_parting[s]})
        if (p > 0.0) bound(static_cast<long>(s), static_cast<long>(t)) = std::min(bound(static_cast<long>(s), static_cast<long>(t)), openings[t] / p);
  return bound;
}

}  // namespace

ArkitHead load_arkit_head(const fs::path& head_folder) {
  ArkitHead head;
  head.rig = head::read_rig(head_folder / "rig" / "rig.json");
  const fs::path shapes_file = head_folder / "arkit.json";
  if (!fs::exists(shapes_file))
    throw Error(shapes_file.string() + ": not found (the head's ARKit shapes; `speechface head make --arkit DIR` writes them)");
  const std::vector<head::Shape> shapes = head::read_shapes(shapes_file, head.rig.cage.vertex_count());
  std::map<std::string, const head::Shape*> by_name;
  for (const head::Shape& s : shapes) by_name[s.name] = &s;
  for (const auto& [set, out] : {std::pair{&arkit_shape_names(), &head.arkit}, std::pair{&oculus_viseme_names(), &head.visemes}})
    for (const std::string& name : *set) {
      const auto it = by_name.find(name);
      if (it == by_name.end()) fail_in_file(shapes_file, "has no shape \"" + name + "\" (it needs ARKit's 52 and Oculus' 15)");
      out->push_back(*it->second);
    }
  for (const rig::MarkerBinding& b : rig::read_binding(head_folder / "binding.toml", head.rig.cage))
    if (index_of(face_marker_names(), b.name) >= 0) head.markers.push_back(b);

  const std::vector<Eigen::Vector3f>& cage = head.rig.cage.positions;
  const std::vector<int> skin = group_vertices(head.rig.cage, "skin");
  const std::set<int> skin_set(skin.begin(), skin.end());
  // The points the solve fits: skin the method's face moves (difference shapes, jaw) or a
  // solved ARKit shape moves by more than 0.1 mm (so a shape that moves what the method keeps
  // still pays for it).
  std::set<int> fit;
  for (const head::Target& t : head.rig.targets)
    for (size_t k = 0; k < t.vertices.size(); ++k)
      if (skin_set.count(t.vertices[k]) && t.deltas[k].norm() > 0.01f) fit.insert(t.vertices[k]);
  for (int v : head.rig.jaw.vertices)
    if (skin_set.count(v)) fit.insert(v);
  for (size_t s = 0; s < head.arkit.size(); ++s)
    if (solved_by_fit(arkit_shape_names()[s]))
      for (size_t k = 0; k < head.arkit[s].vertices.size(); ++k)
        if (skin_set.count(head.arkit[s].vertices[k]) && head.arkit[s].deltas[k].norm() > 0.1f) fit.insert(head.arkit[s].vertices[k]);
  head.fit_points.assign(fit.begin(), fit.end());
  for (size_t k = 0; k < head.rig.lips.vertices.size(); ++k)
    if (head.rig.lips.weights[k] >= 0.5f && fit.count(head.rig.lips.vertices[k])) head.lip_points.push_back(head.rig.lips.vertices[k]);
  if (head.fit_points.empty()) throw Error(head_folder.string() + ": the method's face moves no skin vertex");

  // jawOpen's rotation about the rig's jaw joint, measured on the chin: the skin it moves by
  // more than half its largest move (the rig's jaw carries the teeth; the skin's jaw motion
  // is in the difference shapes).
  const head::Shape& open = head.arkit[static_cast<size_t>(index_of(arkit_shape_names(), "jawOpen"))];
  float largest = 0.0f;
  for (size_t k = 0; k < open.vertices.size(); ++k)
    if (skin_set.count(open.vertices[k])) largest = std::max(largest, open.deltas[k].norm());
  std::map<int, float> chin;
  for (size_t k = 0; k < open.vertices.size(); ++k)
    if (skin_set.count(open.vertices[k]) && open.deltas[k].norm() > 0.5f * largest) chin[open.vertices[k]] = 1.0f;
  head.jaw_open_radians = rotation_of(open, cage, chin, head.rig.jaw.pivot, head.rig.jaw.axis.normalized());
  if (!(head.jaw_open_radians > 0.01f))
    fail_in_file(shapes_file, "jawOpen does not open the jaw of the rig (measured " + std::to_string(head.jaw_open_radians) + " rad)");
  // The gaze eyeLookOutLeft = 1 stands for: the left eye's rotation about the vertical.
  const std::vector<int> eye = group_vertices(head.rig.cage, "eye_left");
  if (!eye.empty()) {
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    std::map<int, float> all;
    for (int v : eye) centre += cage[static_cast<size_t>(v)] / static_cast<float>(eye.size()), all[v] = 1.0f;
    head.eye_look_radians = rotation_of(head.arkit[static_cast<size_t>(index_of(arkit_shape_names(), "eyeLookOutLeft"))], cage,
                                        all, centre, Eigen::Vector3f::UnitY());
  }
  if (!(head.eye_look_radians > 0.01f)) head.eye_look_radians = static_cast<float>(30.0 * M_PI / 180.0);
  return head;
}

std::vector<Eigen::Vector3f> method_face(const head::Rig& rig, const scene::FaceState& face, bool has_jaw) {
  std::vector<Eigen::Vector3f> p = rig.cage.positions;
  for (const head::Target& t : rig.targets) {
    const size_t q = static_cast<size_t>(t.component);
    const float w = q < face.weights.size() ? face.weights[q] : 0.0f;
    const float share = t.positive ? (w > 0.0f ? w / rig.weight_max[q] : 0.0f) : (w < 0.0f ? w / rig.weight_min[q] : 0.0f);
    if (share == 0.0f) continue;
    for (size_t k = 0; k < t.vertices.size(); ++k) p[static_cast<size_t>(t.vertices[k])] += share * t.deltas[k];
  }
  const float jaw = static_cast<float>(jaw_radians_of(rig, face, has_jaw));
  if (jaw != 0.0f) {
    for (size_t k = 0; k < rig.jaw.vertices.size(); ++k) {
      Eigen::Vector3f& v = p[static_cast<size_t>(rig.jaw.vertices[k])];
      const Eigen::AngleAxisf r(jaw * rig.jaw.weights[k], rig.jaw.axis.normalized());
      v = rig.jaw.pivot + r * (v - rig.jaw.pivot);
    }
  }
  return p;
}

Eigen::Vector3f marker_position(const rig::MarkerBinding& m, const std::vector<Eigen::Vector3f>& positions) {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  for (int k = 0; k < 3; ++k) p += m.barycentric[k] * positions[static_cast<size_t>(m.vertices[static_cast<size_t>(k)])];
  return p;
}

std::vector<Eigen::Vector3f> arkit_face(const ArkitHead& head, const ArkitFrame& frame) {
  std::vector<Eigen::Vector3f> p = head.rig.cage.positions;
  auto add = [&](const head::Shape& s, float w) {
    if (w == 0.0f) return;
    for (size_t k = 0; k < s.vertices.size(); ++k) p[static_cast<size_t>(s.vertices[k])] += w * s.deltas[k];
  };
  for (size_t s = 0; s < head.arkit.size(); ++s) add(head.arkit[s], frame.arkit[s]);
  return p;
}

namespace {

// Stacked xyz of `points` of a displacement field.
Eigen::VectorXd at_points(const std::vector<Eigen::Vector3f>& moved, const std::vector<Eigen::Vector3f>& rest,
                          const std::vector<int>& points) {
  Eigen::VectorXd b(3 * static_cast<long>(points.size()));
  for (size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c)
      b[3 * static_cast<long>(i) + c] = moved[static_cast<size_t>(points[i])][c] - rest[static_cast<size_t>(points[i])][c];
  return b;
}

Eigen::MatrixXd basis_of(const std::vector<const head::Shape*>& shapes, const std::vector<int>& points) {
  std::map<int, long> row;
  for (size_t i = 0; i < points.size(); ++i) row[points[i]] = 3 * static_cast<long>(i);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * static_cast<long>(points.size()), static_cast<long>(shapes.size()));
  for (size_t s = 0; s < shapes.size(); ++s)
    for (size_t k = 0; k < shapes[s]->vertices.size(); ++k)
      if (const auto it = row.find(shapes[s]->vertices[k]); it != row.end())
        for (int c = 0; c < 3; ++c) A(it->second + c, static_cast<long>(s)) = shapes[s]->deltas[k][c];
  return A;
}

// Faces of the model's range, for choosing priors: every weight uniform within the model's
// training extremes (weight_min .. weight_max), the jaw from the weights. A fixed seed: the
// same head gets the same priors.
std::vector<scene::FaceState> model_range_samples(const head::Rig& rig, int count) {
  std::mt19937_64 random(20261223);
  std::vector<scene::FaceState> out;
  for (int i = 0; i < count; ++i) {
    scene::FaceState f;
    for (int q = 0; q < rig.components; ++q) {
      std::uniform_real_distribution<double> u(rig.weight_min[static_cast<size_t>(q)], rig.weight_max[static_cast<size_t>(q)]);
      f.weights.push_back(static_cast<float>(u(random)));
    }
    out.push_back(f);
  }
  return out;
}

struct Fit {
  std::vector<int> columns;  // into the shape set
  Eigen::MatrixXd targets;   // fit points x frames
};

}  // namespace

ArkitTrack solve_arkit(const ArkitHead& head, const scene::Animation& anim, const head::Rig* driven) {
  const std::vector<std::string>& names = arkit_shape_names();
  const std::vector<Eigen::Vector3f>& rest = head.rig.cage.positions;
  const int jaw_open = index_of(names, "jawOpen");
  ArkitTrack track;
  track.fps = anim.fps;
  track.frames.resize(anim.frames.size());

  // The solved ARKit columns and their mirror pairs.
  std::vector<int> solved;
  std::vector<const head::Shape*> solved_shapes;
  for (size_t s = 0; s < names.size(); ++s)
    if (solved_by_fit(names[s])) solved.push_back(static_cast<int>(s)), solved_shapes.push_back(&head.arkit[s]);
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < solved.size(); ++i)
    if (const auto m = mirrored_shape_name(names[static_cast<size_t>(solved[i])]); m && tied_by_symmetry(*m))
      for (size_t j = i + 1; j < solved.size(); ++j)
        if (names[static_cast<size_t>(solved[j])] == *m) pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
  const ShapeSolver mouth(basis_of(solved_shapes, head.fit_points), pairs);
  const Eigen::VectorXd jaw_open_column = basis_of({&head.arkit[static_cast<size_t>(jaw_open)]}, head.fit_points).col(0);

  std::vector<const head::Shape*> viseme_shapes;
  for (const head::Shape& s : head.visemes) viseme_shapes.push_back(&s);
  const ShapeSolver visemes(basis_of(viseme_shapes, head.fit_points), {});

  // What the solve needs of the method's face at each frame, taken from one evaluation of
  // it (the method_face of a frame is the costly part): the targets (the whole face at the
  // fit points for the visemes, which carry their own jaw; less what jawOpen, the jaw
  // angle, explains for the mouth solve), the lip opening that bounds the lip-parting shapes,
  // and, when `report` is given, the markers and lip points the fit is reported at.
  auto jaw_open_weight = [&](double jaw) { return std::clamp(jaw / head.jaw_open_radians, 0.0, 1.0); };
  const double rest_gap = lip_marker_gap(head, rest);
  struct Reported {
    std::vector<Eigen::Vector3f> markers, lips;
  };
  auto targets_of = [&](const std::vector<scene::FaceState>& faces, bool has_jaw, Eigen::MatrixXd& mouth_b,
                        Eigen::MatrixXd& viseme_b, std::vector<double>* jaw_weights, std::vector<double>* openings,
                        std::vector<Reported>* report) {
    mouth_b.resize(mouth.rows(), static_cast<long>(faces.size()));
    viseme_b.resize(visemes.rows(), static_cast<long>(faces.size()));
    for (size_t t = 0; t < faces.size(); ++t) {
      // method_face applies no eye or brow shape: the method's mouth alone.
      const std::vector<Eigen::Vector3f> face = method_face(head.rig, faces[t], has_jaw);
      const Eigen::VectorXd whole = at_points(face, rest, head.fit_points);
      const double j = jaw_open_weight(jaw_radians_of(head.rig, faces[t], has_jaw));
      if (jaw_weights) jaw_weights->push_back(j);
      if (openings) openings->push_back(rest_gap < 0 ? 0.0 : std::max(0.0, lip_marker_gap(head, face) - rest_gap));
      if (report) {
        Reported& r = report->emplace_back();
        for (const rig::MarkerBinding& m : head.markers) r.markers.push_back(marker_position(m, face));
        for (int p : head.lip_points) r.lips.push_back(face[static_cast<size_t>(p)]);
      }
      viseme_b.col(static_cast<long>(t)) = whole;
      mouth_b.col(static_cast<long>(t)) = whole - j * jaw_open_column;
    }
  };

  // Priors from the model's range, by cross-validation over the fit points.
  Eigen::MatrixXd sample_mouth, sample_visemes;
  targets_of(model_range_samples(head.rig, 40), false, sample_mouth, sample_visemes, nullptr, nullptr, nullptr);
  const PriorChoice mouth_choice = choose_priors_by_cross_validation(mouth, sample_mouth);
  const PriorChoice viseme_choice = choose_priors_by_cross_validation(visemes, sample_visemes);
  track.priors = mouth_choice.priors;
  track.viseme_priors = viseme_choice.priors;
  // Errors are RMS per coordinate; x sqrt(3) makes them per point (mm).
  track.prior_held_out_rms_mm = mouth_choice.held_out_rms * std::sqrt(3.0);
  track.unregularised_held_out_rms_mm = mouth_choice.unregularised_rms * std::sqrt(3.0);
  if (anim.frames.empty()) return track;

  Eigen::MatrixXd mouth_b, viseme_b;
  std::vector<double> jaw_weights, openings;
  std::vector<Reported> method;
  targets_of(anim.frames, anim.has_jaw, mouth_b, viseme_b, &jaw_weights, &openings, &method);
  track.priors.temporal = choose_temporal_prior(mouth, mouth_b, track.priors);
  track.viseme_priors.temporal = choose_temporal_prior(visemes, viseme_b, track.viseme_priors);
  const Eigen::MatrixXd x = mouth.solve(mouth_b, track.priors, {}, lip_opening_bounds(head, solved_shapes, openings, driven));
  const Eigen::MatrixXd v = visemes.solve(viseme_b, track.viseme_priors);

  auto set = [&](ArkitFrame& f, const char* name, double value) {
    f.arkit[static_cast<size_t>(index_of(names, name))] = static_cast<float>(std::clamp(value, 0.0, 1.0) + 0.0);  // +0: no "-0"
  };
  for (size_t t = 0; t < anim.frames.size(); ++t) {
    ArkitFrame& f = track.frames[t];
    for (size_t i = 0; i < solved.size(); ++i) f.arkit[static_cast<size_t>(solved[i])] = static_cast<float>(x(static_cast<long>(i), static_cast<long>(t)));
    f.arkit[static_cast<size_t>(jaw_open)] = static_cast<float>(jaw_weights[t]);
    double others = 0.0;
    for (size_t i = 1; i < head.visemes.size(); ++i) {
      f.visemes[i] = static_cast<float>(v(static_cast<long>(i), static_cast<long>(t)));
      others += f.visemes[i];
    }
    f.visemes[0] = static_cast<float>(std::clamp(1.0 - others, 0.0, 1.0));  // viseme_sil: what no viseme takes
    // Eyes and brows from their channels (the method's eye motion, pipeline/eye_motion.h).
    const scene::EyeState& e = anim.frames[t].eyes;
    set(f, "eyeBlinkLeft", e.blink_left);
    set(f, "eyeBlinkRight", e.blink_right);
    const double yaw = e.gaze_yaw_radians / head.eye_look_radians, pitch = e.gaze_pitch_radians / head.eye_look_radians;
    set(f, "eyeLookOutLeft", yaw), set(f, "eyeLookInRight", yaw);  // towards the subject's left
    set(f, "eyeLookInLeft", -yaw), set(f, "eyeLookOutRight", -yaw);
    set(f, "eyeLookUpLeft", pitch), set(f, "eyeLookUpRight", pitch);
    set(f, "eyeLookDownLeft", -pitch), set(f, "eyeLookDownRight", -pitch);
    f.left_eye_yaw = f.right_eye_yaw = e.gaze_yaw_radians;
    f.left_eye_pitch = f.right_eye_pitch = e.gaze_pitch_radians;
    set(f, "browOuterUpLeft", e.brow_raise_left);
    set(f, "browOuterUpRight", e.brow_raise_right);
    set(f, "browInnerUp", 0.5 * (e.brow_raise_left + e.brow_raise_right));

    // The fit, where users see it: markers and lips, the method's mouth vs the ARKit mouth
    // (eyes and brows left out of both: they are mapped, not fitted).
    ArkitFrame mouth_only = f;
    for (size_t s = 0; s < names.size(); ++s)
      if (!solved_by_fit(names[s]) && static_cast<int>(s) != jaw_open) mouth_only.arkit[s] = 0.0f;
    const std::vector<Eigen::Vector3f> shown = arkit_face(head, mouth_only);
    double marker_sum = 0.0, lip_sum = 0.0;
    for (size_t i = 0; i < head.markers.size(); ++i)
      marker_sum += (method[t].markers[i] - marker_position(head.markers[i], shown)).norm();
    for (size_t i = 0; i < head.lip_points.size(); ++i)
      lip_sum += (method[t].lips[i] - shown[static_cast<size_t>(head.lip_points[i])]).norm();
    f.marker_residual_mm = head.markers.empty() ? 0.0f : static_cast<float>(marker_sum / static_cast<double>(head.markers.size()));
    f.lip_residual_mm = head.lip_points.empty() ? 0.0f : static_cast<float>(lip_sum / static_cast<double>(head.lip_points.size()));
  }
  return track;
}

}  // namespace speechface::arkit

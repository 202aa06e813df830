// A rig: the control cage with its objects, the difference shapes PCA'q+ / PCA'q- as
// sparse deltas, and the jaw. On disk: RIG/rig.json + the cage OBJ beside it
// (docs/rig-format.md). Built by `speechface rig build` (rig/rig_builder.h), read by the
// renderer and the exporter: that is why the type lives in head/, which they link, and not in
// rig/, which links the face model they must not need.
#pragma once
#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "head/mesh.h"

namespace speechface::head {

struct RigPart {
  std::string group;   // a group of the cage
  int max_level = 4;   // refined at min(scene level, max_level): small parts need less
};

struct Target {         // one difference shape: cage[v] + delta at full share
  int component = 0;    // q, 0-based
  bool positive = true; // PCA'q+ (reached at weight_max[q]) or PCA'q- (at weight_min[q])
  std::vector<int> vertices;
  std::vector<Eigen::Vector3f> deltas;
};

// A named shape beyond the face model's: an eyelid closing ("blink_left", "blink_right"),
// driven by the animation's channel of the same name (0 = rest, 1 = the full shape).
struct Shape {
  std::string name;
  std::vector<int> vertices;
  std::vector<Eigen::Vector3f> deltas;
};

// The lip middles of a head with ARKit shapes: the vertices its mouthClose moves furthest
// down (the upper lip's) and up (the lower lip's), -1 when it moves none; found the same way
// on any rig (the default head's ARKit solve, a user's character's mouth).
std::pair<int, int> lip_middles(const Shape& mouth_close);
// The same of a rig's shapes: its mouthClose found by ARKit name in any spelling
// (canonical_shape_name); {-1, -1} for a rig without one.
std::pair<int, int> lip_middles(const std::vector<Shape>& shapes);

// Where the skin takes the lips' colour: per listed vertex a share 0..1 (the vermilion 1,
// fading to 0 at its border). Empty: the skin is one colour.
struct Region {
  std::vector<int> vertices;
  std::vector<float> weights;
};

struct Jaw {
  Eigen::Vector3f pivot = Eigen::Vector3f::Zero();
  Eigen::Vector3f axis = Eigen::Vector3f::UnitX();  // unit; positive rotation opens the mouth
  std::vector<int> vertices;                          // non-zero weights only
  std::vector<float> weights;
  std::vector<float> degrees_per_weight;              // per component: jaw angle = sum_q c_q w_q
};

struct Rig {
  Mesh cage;
  std::string units = "mm";
  std::vector<RigPart> parts;   // empty: every group at the scene's level
  int components = 0;
  std::vector<float> weight_min, weight_max;
  std::vector<Target> targets;
  Jaw jaw;
  std::vector<Shape> shapes;  // optional; names unique
  Region lips;                // optional
  // Base-colour textures by group: an image file in the rig's folder (PNG, JPEG, ...:
  // whatever OpenImageIO reads), sampled at the cage's UVs. Optional.
  std::map<std::string, std::string> textures;

  // Throws Error("what: ...") when sizes or indices disagree.
  void validate(const std::string& what) const;
};

// rig_json: RIG/rig.json; the cage file is named inside it, relative to it.
Rig read_rig(const std::filesystem::path& rig_json);
// Writes RIG/rig.json and RIG/cage.obj (atomically, deterministic bytes).
void write_rig(const std::filesystem::path& dir, const Rig& rig);

// shapes.json beside a head mesh (written by `head make`, read by `rig build`): named shapes
// on the mesh's vertices, in its units. `vertex_count` bounds the indices.
std::vector<Shape> read_shapes(const std::filesystem::path& path, int vertex_count);
void write_shapes(const std::filesystem::path& path, const std::vector<Shape>& shapes);

}  // namespace speechface::head

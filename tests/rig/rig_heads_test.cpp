// Both heads rigged from the shipped face model: the default head (assets/head) and the
// real MakeHuman head (../shared/data), the latter also rendered at level 2.
#include <gtest/gtest.h>

#include "face/model_file.h"
#include "head/head_loader.h"
#include "render/head_renderer.h"
#include "render/render_job.h"
#include "scene/materials.h"
#include "rig/binding.h"
#include "rig/rig_builder.h"
#include "testing.h"

namespace speechface {
namespace fs = std::filesystem;

namespace {
const fs::path kSource = SPEECHFACE_SOURCE_DIR;

std::vector<rig::BoundMarker> bound(const std::vector<rig::MarkerBinding>& binding) {
  std::vector<rig::BoundMarker> out;
  for (const rig::MarkerBinding& b : binding) out.push_back({b.name, b.position, b.face});
  return out;
}

// The bound point of `name` after applying component q's shape at `share` (+ or -).
Eigen::Vector3f moved_marker(const head::Rig& rig, const rig::MarkerBinding& b, int q, bool positive, float share) {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  for (int k = 0; k < 3; ++k) {
    const int v = b.vertices[static_cast<size_t>(k)];
    Eigen::Vector3f pv = rig.cage.positions[static_cast<size_t>(v)];
    for (const head::Target& t : rig.targets)
      if (t.component == q && t.positive == positive)
        for (size_t i = 0; i < t.vertices.size(); ++i)
          if (t.vertices[i] == v) pv += share * t.deltas[i];
    p += b.barycentric[k] * pv;
  }
  return p;
}
}  // namespace

TEST(RigHeads, TheDefaultHeadsLipsNeverCross) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  const std::vector<rig::MarkerBinding> binding = rig::read_binding(kSource / "assets/head/binding.toml", mesh);
  const face::FaceModelFile model = face::read_face_model(kSource / "assets/model");
  rig::RigBuildReport report;
  const head::Rig rig = rig::build_rig(mesh, bound(binding), model.pca, {}, &report);
  EXPECT_LT(report.alignment_rms, 10.0) << "the head's markers do not match the model's layout";
  auto find = [&](const std::string& name) {
    for (const auto& b : binding)
      if (b.name == name) return b;
    throw Error("no marker " + name);
  };
  // At rest, at PCA'1+ (open) and PCA'1- (pressed): upper-lip points stay above lower-lip ones.
  for (auto [positive, share] : {std::pair{true, 0.0f}, std::pair{true, 1.0f}, std::pair{false, 1.0f}})
    for (auto [up, down] : {std::pair{"lip_upper", "lip_lower"}, std::pair{"lip_upper_side", "lip_lower_side"}}) {
      const float gap = moved_marker(rig, find(up), 0, positive, share).y() - moved_marker(rig, find(down), 0, positive, share).y();
      EXPECT_GT(gap, -0.05f) << up << " below " << down << " at PCA'1" << (positive ? "+" : "-") << " share " << share;
    }
  // Opening (PCA1 at its maximum) parts the lips by millimetres.
  EXPECT_GT(moved_marker(rig, find("lip_upper"), 0, true, 1.0f).y() - moved_marker(rig, find("lip_lower"), 0, true, 1.0f).y(), 3.0f);
}

TEST(RigHeads, TheMakeHumanHeadRigsAndRendersAtLevelTwo) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::string why;
  std::unique_ptr<vk::Context> ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::Mesh body = head::read_obj(data / "makehuman" / "base.obj");
  const std::string groups[] = {"body", "helper-l-eye", "helper-r-eye", "helper-upper-teeth", "helper-lower-teeth",
                                "helper-tongue"};
  const head::Mesh head = head::extract_groups(body, groups, [](const Eigen::Vector3f& p) { return p.y() > 6.0f; }).mesh;
  const std::vector<rig::MarkerBinding> binding = rig::read_binding(kSource / "assets/makehuman/binding.toml", head);
  const face::FaceModelFile model = face::read_face_model(kSource / "assets/model");
  rig::RigBuildOptions options;
  options.skin_groups = {"body"};
  options.jaw_rigid_groups = {"helper-lower-teeth", "helper-tongue"};
  options.cluster_sigma = 0.14f;  // the mesh is in decimetres
  options.midline = 0.03f;
  rig::RigBuildReport report;
  const head::Rig rig = rig::build_rig(head, bound(binding), model.pca, options, &report);
  EXPECT_NEAR(report.scale, 0.01, 0.005) << "mm -> dm";
  EXPECT_LT(report.alignment_rms, 0.1) << "the binding does not follow the model's marker layout (dm)";
  EXPECT_GT(report.moved_vertices, 200);

  const head::HeadGeometry geometry = head::head_from_rig(rig, 2);
  scene::RenderSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.samples = 4;
  settings.shadow_map_size = 256;
  render::HeadRenderer renderer(*ctx, geometry, settings);
  scene::Camera camera;
  camera.position = {0, 7.2f, 7.0f};
  camera.target = {0, 7.2f, 0};
  camera.near_clip = 0.1f;
  camera.far_clip = 100;
  scene::Light key;
  key.direction = {-0.5f, 0.5f, 1};
  key.shadow = true;
  const render::Image img = renderer.render(camera, {{key}, scene::materials_for(geometry.objects, {}), std::nullopt},
                                            {std::vector<float>(static_cast<size_t>(rig.components), 1.0f), 0.1f});
  EXPECT_GT(img.at(32, 24, img.channel_index("id")), 0.0f) << "the head is not in the middle of the frame";
}

}  // namespace speechface

// The head renderer on a small rig built here: a cube cage with two difference
// shapes and a jaw, "refined" at level 0 (identity stencils). The OpenSubdiv path is
// tested in subdiv/ and, end to end, with real meshes.
#include "render/head_renderer.h"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <random>

#include "testing.h"

namespace speechface::render {

namespace {

head::HeadGeometry cube_rig() {
  head::HeadGeometry g;
  for (int i = 0; i < 8; ++i)
    g.base.push_back(glm::vec3((i & 1) ? 50.0f : -50.0f, (i & 2) ? 50.0f : -50.0f, (i & 4) ? 50.0f : -50.0f));
  // Quads, counter-clockwise from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    for (int k : {0, 1, 2, 0, 2, 3}) g.triangles.push_back(static_cast<uint32_t>(q[k]));
    g.triangle_object.push_back(0);
    g.triangle_object.push_back(0);
  }
  g.jaw_weight = {1, 1, 0, 0, 1, 1, 0, 0};  // the bottom face is the "jaw"
  g.jaw_pivot = glm::vec3(0.0f, 0.0f, -50.0f);
  g.jaw_axis = glm::vec3(1.0f, 0.0f, 0.0f);
  g.components = 2;
  g.weight_min = {-2.0f, -1.0f};
  g.weight_max = {3.0f, 1.5f};
  // Target 0 (PCA'1+) pushes the front face out, target 1 (PCA'1-) pulls it in,
  // targets 2/3 widen / narrow vertex 7 only.
  g.delta_offsets.assign(9, 0);
  std::vector<std::vector<glm::vec4>> per_vertex(8);
  for (int v : {4, 5, 6, 7}) {
    per_vertex[v].push_back(glm::vec4(0, 0, 20, 0));
    per_vertex[v].push_back(glm::vec4(0, 0, -15, 1));
  }
  per_vertex[7].push_back(glm::vec4(10, 5, 0, 2));
  per_vertex[7].push_back(glm::vec4(-8, 0, 3, 3));
  for (int v = 0; v < 8; ++v) {
    for (auto& d : per_vertex[v]) g.deltas.push_back(d);
    g.delta_offsets[v + 1] = static_cast<uint32_t>(g.deltas.size());
  }
  g.stencil_offsets.resize(9);
  for (uint32_t v = 0; v < 8; ++v) {
    g.stencil_offsets[v] = v;
    g.stencil_indices.push_back(v);
    g.stencil_weights.push_back(1.0f);
  }
  g.stencil_offsets[8] = 8;
  g.uvs.assign(8, glm::vec2(0.5f));
  g.objects = {"skin"};
  g.object_centre = {glm::vec3(0.0f)};
  head::build_vertex_faces(g);
  return g;
}

Lighting simple_lighting() {
  Lighting l;
  scene::Light key;
  key.direction = glm::vec3(0.3f, 0.5f, 1.0f);
  key.intensity = 1.0f;
  key.shadow = true;
  l.lights.push_back(key);
  l.materials.push_back(scene::Material{});
  return l;
}

scene::Camera front_camera() {
  scene::Camera c;
  c.position = glm::vec3(120.0f, 90.0f, 300.0f);
  c.fov_y_degrees = 40.0f;
  return c;
}

}  // namespace

TEST(HeadGeometry, SharesFollowTheSignOfEachWeight) {
  const head::HeadGeometry g = cube_rig();
  const float w[] = {1.5f, -0.5f};
  const std::vector<float> s = head::target_shares(g, w);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FLOAT_EQ(s[0], 0.5f);   // 1.5 / max 3
  EXPECT_FLOAT_EQ(s[1], 0.0f);
  EXPECT_FLOAT_EQ(s[2], 0.0f);
  EXPECT_FLOAT_EQ(s[3], 0.5f);   // -0.5 / min -1
}

TEST(HeadGeometry, ValidateRejectsOutOfRangeIndices) {
  head::HeadGeometry g = cube_rig();
  g.triangles[5] = 99;
  EXPECT_THROW(g.validate(), Error);
}

TEST(HeadRenderer, GpuDeformMatchesTheCpuOnRandomWeights) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::HeadGeometry g = cube_rig();
  scene::RenderSettings settings;
  settings.width = 32;
  settings.height = 32;
  settings.samples = 1;
  HeadRenderer renderer(*ctx, g, settings);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int trial = 0; trial < 20; ++trial) {
    scene::FaceState face{{u(rng) * 3.0f, u(rng) * 1.5f}, u(rng) * 0.4f};
    const std::vector<glm::vec3> gpu = renderer.deform(face);
    const std::vector<glm::vec3> cpu = head::deform_control_cpu(g, face.weights, face.jaw_radians);
    ASSERT_EQ(gpu.size(), cpu.size());
    for (size_t v = 0; v < cpu.size(); ++v)
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(gpu[v][k], cpu[v][k], 1e-5f * std::max(1.0f, std::abs(cpu[v][k])))
            << "trial " << trial << " vertex " << v << " axis " << k;
  }
}

TEST(HeadRenderer, RendersTheCubeDeterministicallyWithAovs) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::HeadGeometry g = cube_rig();
  scene::RenderSettings settings;
  settings.width = 96;
  settings.height = 64;
  settings.samples = 4;
  settings.transparent = true;
  settings.shadow_map_size = 256;
  HeadRenderer renderer(*ctx, g, settings);
  const scene::FaceState face{{1.0f, 0.0f}, 0.1f};
  const Image a = renderer.render(front_camera(), simple_lighting(), face);
  const Image b = renderer.render(front_camera(), simple_lighting(), face);
  ASSERT_EQ(a.pixels, b.pixels) << "the same frame twice must give the same bits";

  const int A = a.channel_index("A"), id = a.channel_index("id"), Z = a.channel_index("Z"),
            R = a.channel_index("R"), NZ = a.channel_index("N.Z");
  ASSERT_GE(id, 0);
  // Centre: the cube, opaque, object 0 (+1), at a plausible depth, lit.
  EXPECT_EQ(a.at(48, 32, A), 1.0f);
  EXPECT_EQ(a.at(48, 32, id), 1.0f);
  EXPECT_GT(a.at(48, 32, Z), 150.0f);
  EXPECT_LT(a.at(48, 32, Z), 400.0f);
  EXPECT_GT(a.at(48, 32, R), 0.05f);
  EXPECT_GT(std::abs(a.at(48, 32, NZ)) + std::abs(a.at(48, 32, a.channel_index("N.X"))), 0.5f);
  // Corner: transparent background, no object.
  EXPECT_EQ(a.at(0, 0, A), 0.0f);
  EXPECT_EQ(a.at(0, 0, id), 0.0f);
  EXPECT_GT(renderer.timings().raster, 0.0);
}

TEST(HeadRenderer, RefusesSampleCountsTheDeviceLacks) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  scene::RenderSettings settings;
  settings.samples = 3;
  try {
    HeadRenderer r(*ctx, cube_rig(), settings);
    FAIL() << "accepted 3 MSAA samples";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MSAA"), std::string::npos) << e.what();
  }
}

}  // namespace speechface::render

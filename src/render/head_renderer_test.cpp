// The head renderer on a small rig built here: a cube cage with two difference
// shapes and a jaw, "refined" at level 0 (identity stencils). The OpenSubdiv path is
// tested in subdiv/ and, end to end, with real meshes.
#include "render/head_renderer.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <random>
#include <set>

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
  g.corner_uvs.assign(g.triangles.size(), glm::vec2(0.5f));
  g.objects = {"skin"};
  g.object_centre = {glm::vec3(0.0f)};
  head::build_vertex_faces(g);
  return g;
}


// Flat quads at level 0 (identity stencils, no shapes), one object "skin": scenes built
// for one property of the renderer. Each quad: four corners, counter-clockwise from its front.
head::HeadGeometry quads_geometry(const std::vector<std::array<glm::vec3, 4>>& quads) {
  head::HeadGeometry g;
  for (const auto& q : quads) {
    const uint32_t first = static_cast<uint32_t>(g.base.size());
    for (const glm::vec3& p : q) g.base.push_back(p);
    for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) g.triangles.push_back(first + k);
    g.triangle_object.insert(g.triangle_object.end(), 2, 0u);
  }
  const size_t n = g.base.size();
  g.jaw_weight.assign(n, 0.0f);
  g.delta_offsets.assign(n + 1, 0u);
  for (uint32_t v = 0; v < n; ++v) {
    g.stencil_offsets.push_back(v);
    g.stencil_indices.push_back(v);
    g.stencil_weights.push_back(1.0f);
  }
  g.stencil_offsets.push_back(static_cast<uint32_t>(n));
  g.uvs.assign(n, glm::vec2(0.5f));
  g.corner_uvs.assign(g.triangles.size(), glm::vec2(0.5f));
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

// A small image with a small shadow map: these tests check the renderer, not the look.
scene::RenderSettings small_image(int width, int height, int samples) {
  scene::RenderSettings s;
  s.width = width;
  s.height = height;
  s.samples = samples;
  s.shadow_map_size = 256;
  return s;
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
  HeadRenderer renderer(*ctx, g, small_image(32, 32, 1));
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
  scene::RenderSettings settings = small_image(96, 64, 4);
  settings.transparent = true;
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

// Only screen tiles a triangle reaches are shaded, and an empty tile is cleared only when
// it may still hold an earlier frame's surface: whatever a renderer drew before, a frame
// must come out as a fresh renderer draws it. The cameras move the cube across the image
// and, last, so close that it reaches behind the camera (every tile is then shaded).
TEST(HeadRenderer, AFrameDoesNotDependOnTheFramesBeforeIt) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::HeadGeometry g = cube_rig();
  const scene::RenderSettings settings = small_image(120, 72, 4);
  std::vector<scene::Camera> cameras(4, front_camera());
  cameras[0].target = glm::vec3(-90.0f, 0.0f, 0.0f);  // the cube on the right
  cameras[1].target = glm::vec3(90.0f, 0.0f, 0.0f);   // on the left
  cameras[2].position = glm::vec3(20.0f, 10.0f, 60.0f);
  cameras[2].near_clip = 1.0f;                        // inside the cube's reach: vertices behind
  cameras[3] = cameras[0];
  const scene::FaceState face{{0.5f, 0.2f}, 0.05f};
  HeadRenderer reused(*ctx, g, settings);
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Image after_others = reused.render(cameras[i], simple_lighting(), face);
    HeadRenderer fresh(*ctx, g, settings);
    const Image alone = fresh.render(cameras[i], simple_lighting(), face);
    ASSERT_EQ(after_others.pixels, alone.pixels) << "camera " << i;
  }
  // The cube moved: the frames differ, and each shows some of it and some background.
  const Image right = reused.render(cameras[0], simple_lighting(), face);
  const Image left = reused.render(cameras[1], simple_lighting(), face);
  EXPECT_NE(right.pixels, left.pixels);
  auto cube_columns = [](const Image& image) {  // mean column of the cube's pixels, and their share
    const int id = image.channel_index("id");
    double sum = 0.0, n = 0.0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (image.at(x, y, id) == 1.0f) sum += x, n += 1.0;
    return std::pair{sum / std::max(n, 1.0), n / (image.width * image.height)};
  };
  // Every pixel whose centre lies a pixel or more inside a projected triangle shows the
  // cube (a tile left unshaded would leave a hole), none well outside their box does.
  for (const Image* image : {&right, &left}) {
    const scene::Camera& cam = image == &right ? cameras[0] : cameras[1];
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(cam.fov_y_degrees), 120.0f / 72.0f, cam.near_clip,
                                           cam.far_clip);
    proj[1][1] *= -1.0f;
    const glm::mat4 view_proj = proj * glm::lookAtRH(cam.position, cam.target, cam.up);
    const std::vector<glm::vec3> corners = reused.deform(face);
    std::vector<glm::vec2> screen;
    glm::vec2 lo(1e9f), hi(-1e9f);
    for (const glm::vec3& c : corners) {
      const glm::vec4 q = view_proj * glm::vec4(c, 1.0f);
      screen.push_back((glm::vec2(q) / q.w * 0.5f + 0.5f) * glm::vec2(120.0f, 72.0f));
      lo = glm::min(lo, screen.back());
      hi = glm::max(hi, screen.back());
    }
    const int id = image->channel_index("id");
    int interior = 0;
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 120; ++x) {
        const glm::vec2 p(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        bool deep_inside = false;
        for (size_t t = 0; t + 2 < g.triangles.size(); t += 3) {
          float least = 1e9f, most = -1e9f;  // signed distances to the edges, in pixels
          for (int e = 0; e < 3; ++e) {
            const glm::vec2 a = screen[g.triangles[t + e]], d = screen[g.triangles[t + (e + 1) % 3]] - a;
            const float side = (d.x * (p.y - a.y) - d.y * (p.x - a.x)) / glm::length(d);
            least = std::min(least, side);
            most = std::max(most, side);
          }
          deep_inside = deep_inside || least >= 1.0f || most <= -1.0f;  // either winding
        }
        if (deep_inside) {
          ++interior;
          ASSERT_EQ(image->at(x, y, id), 1.0f) << "pixel " << x << "," << y << " inside the cube";
        }
        if (p.x < lo.x - 2 || p.x > hi.x + 2 || p.y < lo.y - 2 || p.y > hi.y + 2) {
          ASSERT_EQ(image->at(x, y, id), 0.0f) << "pixel " << x << "," << y << " outside the cube";
        }
      }
    EXPECT_GT(interior, 300);
  }
  const auto [right_x, right_share] = cube_columns(right);
  const auto [left_x, left_share] = cube_columns(left);
  EXPECT_GT(right_x, 70.0);
  EXPECT_LT(left_x, 50.0);
  for (double share : {right_share, left_share}) {
    EXPECT_GT(share, 0.05);
    EXPECT_LT(share, 0.8);
  }
}


// A floor reaching behind the camera: its triangles' corners behind it project to nothing,
// and the shading pass meets each pixel's ray with their plane (triangle_setup.comp's
// homogeneous set-up): every pixel below the horizon sees the floor at the depth of that
// meeting, none above it does.
TEST(HeadRenderer, TrianglesReachingBehindTheCameraAreSeenAtTheirTrueDepth) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const float below = 50.0f, reach = 2000.0f;
  const head::HeadGeometry g = quads_geometry(
      {{glm::vec3(-reach, -below, reach), glm::vec3(reach, -below, reach), glm::vec3(reach, -below, -reach),
        glm::vec3(-reach, -below, -reach)}});
  const scene::RenderSettings settings = small_image(80, 64, 4);
  scene::Camera camera;
  camera.position = glm::vec3(0.0f);
  camera.target = glm::vec3(0.0f, 0.0f, -100.0f);
  camera.fov_y_degrees = 60.0f;
  camera.near_clip = 1.0f;
  camera.far_clip = 10000.0f;
  HeadRenderer renderer(*ctx, g, settings);
  const Image image = renderer.render(camera, simple_lighting(), scene::FaceState{{0.0f, 0.0f}, 0.0f});
  const int Z = image.channel_index("Z"), id = image.channel_index("id");
  const float t = std::tan(glm::radians(camera.fov_y_degrees) / 2.0f);
  int floor_pixels = 0;
  for (int y = 0; y < image.height; ++y) {
    // The pixel centre's NDC y, down the image (Vulkan's framebuffer): the floor is below.
    const float ndc_y = (static_cast<float>(y) + 0.5f) / static_cast<float>(image.height) * 2.0f - 1.0f;
    for (int x = 0; x < image.width; ++x) {
      if (ndc_y < 0.0f) {
        EXPECT_EQ(image.at(x, y, id), 0.0f) << "above the horizon at " << x << ", " << y;
        continue;
      }
      // Far rows meet the floor beyond its edge; the near ones lie on it.
      const float depth = below / (t * ndc_y);
      if (depth > 0.5f * reach) continue;
      ASSERT_EQ(image.at(x, y, id), 1.0f) << "the floor at " << x << ", " << y;
      EXPECT_NEAR(image.at(x, y, Z), depth, 1e-3f * depth) << x << ", " << y;
      ++floor_pixels;
    }
  }
  EXPECT_GT(floor_pixels, image.width * image.height / 3);
}

// The shading pass is built for the parts of the code a frame's lighting uses (an
// environment, the shadow maps cast, textured eyes): a renderer that has lit frames one way
// renders a frame lit another way as a fresh one does.
TEST(HeadRenderer, AFrameLitAnotherWayMatchesAFreshRenderersFrame) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::HeadGeometry g = cube_rig();
  const scene::RenderSettings settings = small_image(96, 64, 4);
  const scene::FaceState face{{0.5f, 0.2f}, 0.05f};
  std::vector<Lighting> lightings(5, simple_lighting());
  lightings[1].environment = ShCoefficients{};
  for (glm::vec3& c : *lightings[1].environment) c = glm::vec3(0.2f, 0.3f, 0.4f);
  lightings[2].lights[0].shadow = false;
  scene::Light rim;
  rim.direction = glm::vec3(-0.4f, 0.3f, -1.0f);
  rim.shadow = true;
  lightings[3].lights.push_back(rim);
  HeadRenderer reused(*ctx, g, settings);
  std::vector<std::vector<float>> frames;
  for (size_t i = 0; i < lightings.size(); ++i) {
    const Image after_others = reused.render(front_camera(), lightings[i], face);
    HeadRenderer fresh(*ctx, g, settings);
    ASSERT_EQ(after_others.pixels, fresh.render(front_camera(), lightings[i], face).pixels) << "lighting " << i;
    frames.push_back(after_others.pixels);
  }
  // Each lighting shows: the environment, the key's shadow and the rim change the frame.
  for (size_t i = 1; i < 4; ++i) EXPECT_NE(frames[i], frames[0]) << "lighting " << i;
  EXPECT_EQ(frames[4], frames[0]);
}

// Issue 32: a key light has a size, so a straight occluder's shadow edge is a penumbra that
// rises smoothly. A floor lit at 45 deg past the top of a wall 100 mm high, seen at the
// demo portrait's scale (0.35 mm a pixel at 720p): across the edge the floor's brightness
// must rise without a step back over at least 3 pixels (10 % to 90 %). With the penumbra
// set to 0 the same measure finds the hard edge of one lookup (under 2 pixels): it can fail.
TEST(HeadRenderer, ASoftKeyLightsShadowEdgeRisesMonotonicallyOverPixels) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::HeadGeometry g = quads_geometry({
      {glm::vec3(-300, -200, 0), glm::vec3(300, -200, 0), glm::vec3(300, 200, 0), glm::vec3(-300, 200, 0)},  // floor
      // The wall: both its faces (the shadow map keeps one side of every surface).
      {glm::vec3(-250, -200, 0), glm::vec3(-250, 200, 0), glm::vec3(-250, 200, 100), glm::vec3(-250, -200, 100)},
      {glm::vec3(-250, -200, 0), glm::vec3(-250, -200, 100), glm::vec3(-250, 200, 100), glm::vec3(-250, 200, 0)},
  });
  Lighting lighting;
  scene::Light key;
  key.direction = glm::vec3(-1.0f, 0.0f, 1.0f);  // towards the light: the wall's top shades x < -150
  key.shadow = true;
  lighting.lights.push_back(key);
  lighting.materials.push_back(scene::Material{});
  scene::Camera camera;
  camera.position = glm::vec3(-150.0f, 0.0f, 1000.0f);
  camera.target = glm::vec3(-150.0f, 0.0f, 0.0f);
  camera.fov_y_degrees = 14.5f;  // 254 mm over 720 rows: 0.35 mm a pixel
  auto edge_width = [&](float penumbra, bool* monotonic) {
    scene::RenderSettings settings;
    settings.width = 1280;
    settings.height = 720;
    settings.shadow_penumbra = penumbra;
    HeadRenderer renderer(*ctx, g, settings, {"beauty"});
    const Image image = renderer.render(camera, lighting, scene::FaceState{});
    const int R = image.channel_index("R");
    // The middle row, from well inside the shadow to well inside the light (the edge is at
    // the image's centre, x = 640).
    std::vector<double> row;
    for (int x = 600; x <= 680; ++x) row.push_back(image.at(x, 360, R));
    const double dark = row.front(), lit = row.back();
    EXPECT_GT(lit, 2.0 * dark) << "no shadow edge in the row";
    *monotonic = true;
    for (size_t i = 1; i < row.size(); ++i)
      if (row[i] < row[i - 1] - 1e-3 * lit) *monotonic = false;
    auto crossing = [&](double level) {
      for (size_t i = 1; i < row.size(); ++i)
        if (row[i] >= level && row[i - 1] < level)
          return static_cast<double>(i - 1) + (level - row[i - 1]) / (row[i] - row[i - 1]);
      return -1.0;
    };
    return crossing(dark + 0.9 * (lit - dark)) - crossing(dark + 0.1 * (lit - dark));
  };
  bool monotonic = false;
  const double soft = edge_width(2.0f, &monotonic);
  EXPECT_TRUE(monotonic) << "the penumbra steps back";
  EXPECT_GE(soft, 3.0) << "a 2 mm penumbra rises over " << soft << " pixels";
  const double hard = edge_width(0.0f, &monotonic);
  std::printf("shadow edge, 10 %% to 90 %%: %.2f pixels with a 2 mm penumbra, %.2f with none\n", soft, hard);
  EXPECT_LT(hard, 2.0) << "penumbra 0 should be the hard edge, got " << hard << " pixels";
}

// Issue 32: a rim light casts too (a second shadow map). A wall on a floor between two lights
// from opposite sides: each light's shadow falls on its own side's far side of the wall. With
// both casting, the floor in light B's shadow gets exactly what light A alone gives it, and
// the other way round; with only the first casting (as before: a second `shadow = true` was
// ignored) B's light lands in its own shadow.
TEST(HeadRenderer, ASecondCastingLightShadowsWhatItCannotSee) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::HeadGeometry g = quads_geometry({
      {glm::vec3(-450, -200, 0), glm::vec3(300, -200, 0), glm::vec3(300, 200, 0), glm::vec3(-450, 200, 0)},
      {glm::vec3(-250, -200, 0), glm::vec3(-250, 200, 0), glm::vec3(-250, 200, 100), glm::vec3(-250, -200, 100)},
      {glm::vec3(-250, -200, 0), glm::vec3(-250, -200, 100), glm::vec3(-250, 200, 100), glm::vec3(-250, 200, 0)},
  });
  scene::Light a, b;
  a.direction = glm::vec3(1.0f, 0.0f, 1.0f);   // from +x: the wall shades -350 < x < -250
  b.direction = glm::vec3(-1.0f, 0.0f, 0.8f);  // from -x: the wall shades -250 < x < -125
  b.intensity = 0.7f;
  scene::Camera camera;
  camera.position = glm::vec3(-150.0f, 0.0f, 1000.0f);
  camera.target = glm::vec3(-150.0f, 0.0f, 0.0f);
  camera.fov_y_degrees = 14.5f;  // 254 mm over the rows, 452 mm over the columns
  scene::RenderSettings settings = small_image(640, 360, 4);
  settings.shadow_map_size = 1024;
  HeadRenderer renderer(*ctx, g, settings, {"beauty"});
  // The floor's red at world x (the row through the middle).
  auto floor_at = [&](const std::vector<scene::Light>& lights, std::initializer_list<float> xs) {
    Lighting lighting;
    lighting.lights = lights;
    lighting.materials.push_back(scene::Material{});
    const Image image = renderer.render(camera, lighting, scene::FaceState{});
    std::vector<double> out;
    for (float x : xs) out.push_back(image.at(static_cast<int>((x + 376.0f) / 452.0f * 640.0f), 180, image.channel_index("R")));
    return out;
  };
  a.shadow = b.shadow = true;
  const std::vector<double> both = floor_at({a, b}, {-200.0f, -300.0f});
  const std::vector<double> a_alone = floor_at({a}, {-200.0f, -300.0f});
  const std::vector<double> b_alone = floor_at({b}, {-200.0f, -300.0f});
  b.shadow = false;
  const std::vector<double> only_a_casts = floor_at({a, b}, {-200.0f, -300.0f});
  // x = -200: in B's shadow, lit by A; x = -300: in A's shadow, lit by B.
  EXPECT_NEAR(both[0], a_alone[0], 0.01 * a_alone[0]) << "B's light reached its own shadow";
  EXPECT_NEAR(both[1], b_alone[1], 0.01 * b_alone[1]) << "A's light reached its own shadow";
  EXPECT_GT(only_a_casts[0], both[0] + 0.2 * a_alone[0]) << "without B's map its light should land there";
  EXPECT_GT(a_alone[0], 3.0 * a_alone[1]) << "A's own shadow is missing";
}

// A card's alpha becomes coverage (cutout.frag): a black brow card of alpha 0.3 in front of a
// lit white quad leaves it 0.7 of its light on average, as blending would. Fixed-function alpha
// to coverage gave every pixel of one alpha the same count of the 4 samples (1 or 2: 0.75 or
// 0.5 of the light, the brows' soft alpha in 5 flat tones); the dithered count varies from
// pixel to pixel so that its mean is the alpha.
TEST(HeadRenderer, ACardsAlphaIsItsMeanCoverage) {
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  head::HeadGeometry g = quads_geometry({
      {glm::vec3(-100, -100, 0), glm::vec3(100, -100, 0), glm::vec3(100, 100, 0), glm::vec3(-100, 100, 0)},
      {glm::vec3(-60, -60, 10), glm::vec3(60, -60, 10), glm::vec3(60, 60, 10), glm::vec3(-60, 60, 10)},
  });
  g.objects = {"skin", "eyebrows"};
  g.object_centre.assign(2, glm::vec3(0.0f));
  g.triangle_object = {0, 0, 1, 1};
  head::ObjectTexture strands{8, 8, {}};
  for (int i = 0; i < 64; ++i) strands.rgba.insert(strands.rgba.end(), {255, 255, 255, 77});  // alpha 0.302
  g.object_textures = {head::ObjectTexture{}, strands};
  Lighting lighting;
  scene::Light key;
  key.direction = glm::vec3(0.0f, 0.0f, 1.0f);
  lighting.lights.push_back(key);
  scene::Material white, black;
  white.base_colour = glm::vec3(1.0f);
  black.base_colour = glm::vec3(0.0f);
  white.specular = black.specular = 0.0f;
  lighting.materials = {white, black};
  scene::Camera camera;
  camera.position = glm::vec3(0.0f, 0.0f, 400.0f);
  camera.fov_y_degrees = 30.0f;
  auto mean_red = [&](const Lighting& l, int samples = 4) {
    HeadRenderer renderer(*ctx, g, small_image(160, 160, samples), {"beauty"});
    const Image image = renderer.render(camera, l, scene::FaceState{});
    double sum = 0.0;
    std::set<float> values;
    for (int y = 60; y < 100; ++y)
      for (int x = 60; x < 100; ++x) {
        sum += image.at(x, y, 0);
        values.insert(image.at(x, y, 0));
      }
    return std::pair{sum / 1600.0, values.size()};
  };
  Lighting hidden = lighting;
  hidden.materials[1].hidden = true;
  const double lit = mean_red(hidden).first;
  const auto [behind, tones] = mean_red(lighting);
  std::printf("behind a card of alpha 0.30: %.3f of the light, %zu tones\n", behind / lit, tones);
  ASSERT_GT(lit, 0.1);
  EXPECT_NEAR(behind / lit, 1.0 - 77.0 / 255.0, 0.02) << "a card of alpha 0.3 should leave 0.7 of the light";
  EXPECT_GE(tones, 2u) << "one count of samples at every pixel";
  // One sample: the alpha test at 0.5, no halftone: a 0.3 card is not drawn.
  const auto [one_sample, one_sample_tones] = mean_red(lighting, 1);
  EXPECT_NEAR(one_sample / lit, 1.0, 1e-6);
  EXPECT_EQ(one_sample_tones, 1u);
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

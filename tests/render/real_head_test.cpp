// The renderer on the real MakeHuman head: the GPU's morph + jaw + stencils against the
// CPU reference (deform_control_cpu, then OpenSubdiv's own Far::StencilTable::UpdateValues
// per part), and byte-identical EXRs from two renders of one scene.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "fixtures/makehuman_rig.h"
#include "head/head_loader.h"
#include "render/head_renderer.h"
#include "render/render_job.h"
#include "scene/animation.h"
#include "scene/scene_file.h"
#include "head/subdiv.h"
#include "testing.h"

namespace speechface {
namespace fs = std::filesystem;

namespace {
std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(RealHead, GpuDeformationMatchesOpenSubdivOnTheCpu) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const head::Rig rig = testing::makehuman_head_rig(data);
  const int level = 2;
  const head::HeadGeometry head = head::head_from_rig(rig, level);
  scene::RenderSettings settings;
  settings.width = 16;
  settings.height = 16;
  settings.samples = 1;
  render::HeadRenderer renderer(*ctx, head, settings);

  // The same parts, refined on the CPU by OpenSubdiv itself.
  std::vector<head::Refined> parts;
  for (const head::RigPart& p : rig.parts) {
    const std::string names[] = {p.group};
    parts.push_back(head::refine(head::extract_groups(rig.cage, names).mesh, std::min(level, p.max_level)));
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int trial = 0; trial < 5; ++trial) {
    const scene::FaceState face{{u(rng), u(rng)}, 0.25f * std::abs(u(rng))};
    const std::vector<glm::vec3> gpu = renderer.deform(face);
    const std::vector<glm::vec3> cage = head::deform_control_cpu(head, face.weights, face.jaw_radians);
    size_t control0 = 0, refined0 = 0;
    double worst = 0.0;
    for (const head::Refined& r : parts) {
      std::vector<Eigen::Vector3f> control(static_cast<size_t>(r.control_vertices));
      for (size_t i = 0; i < control.size(); ++i) {
        const glm::vec3& c = cage[control0 + i];
        control[i] = Eigen::Vector3f(c.x, c.y, c.z);
      }
      std::vector<Eigen::Vector3f> cpu(static_cast<size_t>(r.refined_vertices));
      head::apply_stencils_cpu(r, control, cpu);
      for (size_t i = 0; i < cpu.size(); ++i)
        for (int k = 0; k < 3; ++k) {
          const double rel = std::abs(gpu[refined0 + i][k] - cpu[i][k]) / std::max(1.0f, std::abs(cpu[i][k]));
          worst = std::max(worst, rel);
        }
      control0 += control.size();
      refined0 += cpu.size();
    }
    ASSERT_EQ(refined0, gpu.size());
    EXPECT_LT(worst, 1e-5) << "trial " << trial;
  }
}

TEST(RealHead, TheSameSceneTwiceGivesTheSameBytes) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  ctx.reset();
  testing::TempDir dir;
  head::write_rig(dir.path() / "rig", testing::makehuman_head_rig(data));
  fs::create_directories(dir.path() / "case");
  fs::copy_file(fs::path(SPEECHFACE_SOURCE_DIR) / "tests/render/transparent_aovs/scene.toml",
                dir.path() / "case" / "scene.toml", fs::copy_options::overwrite_existing);
  const scene::Scene scene = scene::load_scene(dir.path() / "case" / "scene.toml");
  for (const char* out : {"a", "b"}) {
    render::RenderJobOptions o;
    o.out = dir.path() / out;
    o.quiet = true;
    render::run_render_job(scene, o);
  }
  const std::string a = bytes(dir.path() / "a" / "frame_0000.exr");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == bytes(dir.path() / "b" / "frame_0000.exr")) << "two renders of one scene differ";
}

}  // namespace speechface

namespace speechface {
TEST(RealHead, AnAnimatedSceneRunsForTheAnimationsLength) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  ctx.reset();
  testing::TempDir dir;
  head::write_rig(dir.path() / "rig", testing::makehuman_head_rig(data));
  // 0.96 s at 50 fps, no jaw track: the renderer derives the jaw from the rig.
  scene::Animation anim;
  anim.fps = 50;
  anim.components = 2;
  anim.has_jaw = false;
  for (int i = 0; i < 48; ++i) anim.frames.push_back({{static_cast<float>(i) / 47.0f, 0.0f}, 0.0f});
  scene::write_animation_json(dir.path() / "anim.json", anim);
  std::ofstream(dir.path() / "scene.toml") << "[output]\nwidth = 32\nheight = 24\nfps = 25\naovs = [\"beauty\"]\n"
                                              "[camera]\nposition = [0, 680, 480]\ntarget = [0, 665, 100]\n"
                                              "[head]\nrig = \"rig/rig.json\"\n[animation]\nfile = \"anim.json\"\n"
                                              "[render]\nsubdivision = 0\nsamples = 1\n";
  render::RenderJobOptions o;
  o.quiet = true;
  const render::RenderJobResult r = render::run_render_job(scene::load_scene(dir.path() / "scene.toml"), o);
  EXPECT_EQ(r.rendered, 24);  // 0.96 s x 25 fps: frames 0..23
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "frame_0023.exr"));
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "frame_0024.exr"));
}
}  // namespace speechface

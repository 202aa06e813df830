// Render-stage benchmarks on the machine's Vulkan device: the MakeHuman head (real
// topology, from ../shared/data) at 1280x720, MSAA 4, levels 2 and 3, per stage from GPU
// timestamps, the trivial-shader raster floor, EXR encoding, and the CPU reference of
// morph + stencils for the GPU/CPU ratio.
#include <algorithm>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "core/shape_names.h"
#include "fixtures/makehuman_rig.h"
#include "render/exr.h"
#include "render/frame_writer.h"
#include "head/head_loader.h"
#include "render/framing.h"
#include "render/head_renderer.h"
#include "render/render_job.h"
#include "scene/materials.h"
#include "render/test_scene.h"
#include "head/subdiv.h"
#include "testing.h"

namespace {
using namespace speechface;

const head::Rig& head_rig() {
  static const head::Rig rig = testing::makehuman_head_rig(testing::shared_data_dir());
  return rig;
}

scene::Camera camera() {
  scene::Camera c;
  c.position = {0, 730, 760};
  c.target = {0, 720, 60};
  c.fov_y_degrees = 25;
  return c;
}

// `rim_shadow`: the shipped scenes' lights (scenes/demo.toml: a rim from behind that casts
// its own shadow) instead of the key and fill the series was first taken with.
render::Lighting lighting(const head::HeadGeometry& head, bool rim_shadow = false) {
  scene::Light key;
  key.direction = {-0.6f, 0.55f, 0.8f};
  key.intensity = 2.2f;
  key.shadow = true;
  scene::Light fill;
  fill.type = scene::Light::Type::point;
  fill.position = {500, 700, 600};
  fill.intensity = 250000;
  if (!rim_shadow) return {{key, fill}, scene::materials_for(head.objects, {})};
  key.intensity = 1.3f;
  fill.position = {500, 100, 600};
  fill.intensity = 120000;
  scene::Light rim;
  rim.direction = {0.3f, 0.4f, -1.0f};
  rim.intensity = 0.8f;
  rim.shadow = true;
  return {{key, fill, rim}, scene::materials_for(head.objects, {})};
}

// Renders frames of `head` and reports the mean per-stage GPU times and the raster floor.
void time_frames(benchmark::State& state, const head::HeadGeometry& head, const scene::Camera& view,
                 const std::vector<std::string>& aovs, float shadow_penumbra = scene::RenderSettings{}.shadow_penumbra,
                 bool rim_shadow = false) {
  vk::Context ctx;
  scene::RenderSettings settings;
  settings.shadow_penumbra = shadow_penumbra;
  settings.width = 1280;
  settings.height = 720;
  settings.samples = 4;
  render::HeadRenderer renderer(ctx, head, settings, aovs);
  const render::Lighting light = lighting(head, rim_shadow);
  std::map<std::string, double> sum;
  int n = 0;
  scene::FaceState previous;
  previous.weights = {0.0f, 0.3f};
  // As render jobs do: a written frame's memory is reused (and the first frame, which
  // also compiles pipelines on first use, is not timed).
  std::vector<float> storage = renderer.render(view, light, previous, &previous).pixels;
  for (auto _ : state) {
    scene::FaceState face;
    face.weights = {0.5f * static_cast<float>(n % 3) - 0.5f, 0.3f};
    face.jaw_radians = 0.1f;
    // A character's named shapes (the default head has none of these names).
    face.shapes.assign(named_shape_names().size(), 0.0f);
    face.shapes[static_cast<size_t>(named_shape_index("jawOpen"))] = 0.2f * static_cast<float>(n % 3);
    face.shapes[static_cast<size_t>(named_shape_index("mouthFunnel"))] = 0.3f;
    render::Image image = renderer.render(view, light, face, &previous, std::move(storage));
    benchmark::DoNotOptimize(image.pixels.data());
    storage = std::move(image.pixels);
    previous = face;
    const render::StageTimings& t = renderer.timings();
    sum["morph_ms"] += t.morph, sum["jaw_ms"] += t.jaw, sum["stencil_ms"] += t.stencils;
    sum["normals_ms"] += t.normals, sum["shadow_ms"] += t.shadow, sum["raster_ms"] += t.raster;
    sum["shade_ms"] += t.shade, sum["readback_ms"] += t.readback;
    ++n;
  }
  for (auto& [k, v] : sum) state.counters[k] = v / n;
  // Issue 16's measure: the frame's stages (GPU timestamps and the readback) against the
  // raster floor timed right after them, so both see the machine in the same state: the
  // median of three, as one swung with this VM's speed by 10 %. (Timed between frames
  // instead, the floor's 29 MB target evicts the frame's data and slows the frames.)
  std::vector<double> floors;
  for (int i = 0; i < 3; ++i) floors.push_back(renderer.raster_floor_ms());
  std::sort(floors.begin(), floors.end());
  const double floor_ms = floors[1];
  double frame_ms = 0.0;
  for (auto& [k, v] : sum) frame_ms += v / n;
  state.counters["raster_floor_ms"] = floor_ms;
  state.counters["frame_ms"] = frame_ms;
  state.counters["floor_ratio"] = frame_ms / floor_ms;
  state.counters["triangles"] = static_cast<double>(head.triangle_count());
  state.counters["refined_vertices"] = static_cast<double>(head.refined_count());
  state.SetLabel(ctx.info().name);
}

// The tests' fixture rig (MakeHuman from ../shared, helper teeth): the series the speed
// issue's numbers were first taken on.
void BM_HeadFrame(benchmark::State& state) {
  if (testing::shared_data_dir().empty()) return state.SkipWithError("../shared/data missing");
  time_frames(state, head::head_from_rig(head_rig(), static_cast<int>(state.range(0))), camera(),
              render::default_aovs());
}
BENCHMARK(BM_HeadFrame)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

// The head every scene gets by default (assets/head: modelled teeth, lids, lips, palate,
// brows and lashes, its textures) framed as a scene without [camera] frames it: the look the
// product ships.
const head::HeadGeometry& shipped_head() {
  static const render::SceneHead head =
      render::load_scene_head(std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets/head/rig/rig.json", 2);
  return head.geometry;
}

// Arg: the key light's penumbra in mm (issue 32: 2, the default; 0, the hard edge of one lookup).
void BM_ShippedHeadFrame(benchmark::State& state) {
  time_frames(state, shipped_head(), render::portrait_camera(shipped_head(), 1280, 720), render::default_aovs(),
              static_cast<float>(state.range(0)));
}
BENCHMARK(BM_ShippedHeadFrame)->Arg(2)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The shipped scenes' three lights, the rim casting its own (hard) shadow: what the demo's
// frames pay for the second shadow map (issue 32).
void BM_ShippedHeadFrameRimShadow(benchmark::State& state) {
  time_frames(state, shipped_head(), render::portrait_camera(shipped_head(), 1280, 720), render::default_aovs(),
              scene::RenderSettings{}.shadow_penumbra, true);
}
BENCHMARK(BM_ShippedHeadFrameRimShadow)->Unit(benchmark::kMillisecond)->UseRealTime();

// A user's character (the shipped Face Cap head, FBX through character/), its ARKit shapes
// driven, framed as a scene without [camera] frames it: issue 31's 2x-the-floor measure.
const render::SceneHead& facecap_character() {
  static const render::SceneHead character = render::load_scene_head(
      std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets/characters/facecap/FaceCapHeadGeneric.fbx", 2);
  return character;
}
void BM_CharacterFrame(benchmark::State& state) {
  const head::HeadGeometry& head = facecap_character().geometry;
  time_frames(state, head, render::portrait_camera(head, 1280, 720), render::default_aovs());
}
BENCHMARK(BM_CharacterFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The character as scenes/facecap.toml lights it: the key, the fill and the rim, which casts
// a second (hard) shadow.
void BM_CharacterFrameRimShadow(benchmark::State& state) {
  const head::HeadGeometry& head = facecap_character().geometry;
  time_frames(state, head, render::portrait_camera(head, 1280, 720), render::default_aovs(),
              scene::RenderSettings{}.shadow_penumbra, true);
}
BENCHMARK(BM_CharacterFrameRimShadow)->Unit(benchmark::kMillisecond)->UseRealTime();

// What each AOV group adds to a frame: the groups of aov_names() up to range(0).
void BM_AovCost(benchmark::State& state) {
  const std::vector<std::string>& names = render::aov_names();
  const std::vector<std::string> aovs(names.begin(), names.begin() + state.range(0) + 1);
  time_frames(state, shipped_head(), render::portrait_camera(shipped_head(), 1280, 720), aovs);
  state.SetLabel("+" + aovs.back());
}
BENCHMARK(BM_AovCost)->DenseRange(0, 6)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole job's steady state: render + EXR writes on the writer threads.
void BM_HeadFramesWithWriter(benchmark::State& state) {
  if (testing::shared_data_dir().empty()) return state.SkipWithError("../shared/data missing");
  vk::Context ctx;
  const head::HeadGeometry head = head::head_from_rig(head_rig(), static_cast<int>(state.range(0)));
  scene::RenderSettings settings;
  settings.width = 1280;
  settings.height = 720;
  settings.samples = 4;
  render::HeadRenderer renderer(ctx, head, settings);
  const render::Lighting light = lighting(head);
  const auto dir = std::filesystem::temp_directory_path() / "speechface-bench-frames";
  render::FrameWriter writer(2, 2);
  int n = 0;
  scene::FaceState face;
  face.weights = {0.2f, 0.0f};
  face.jaw_radians = 0.05f;
  for (auto _ : state) {
    render::Image img = renderer.render(camera(), light, face, nullptr, writer.recycled_pixels());
    writer.submit(dir / ("f" + std::to_string(n++ % 4) + ".exr"), std::move(img), {});
  }
  writer.finish();
  std::filesystem::remove_all(dir);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HeadFramesWithWriter)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CpuMorphAndStencils(benchmark::State& state) {
  if (testing::shared_data_dir().empty()) return state.SkipWithError("../shared/data missing");
  const head::Rig& rig = head_rig();
  const head::HeadGeometry head = head::head_from_rig(rig, static_cast<int>(state.range(0)));
  // The CPU reference per frame: morph + jaw (head::deform_control_cpu) then the skin's
  // OpenSubdiv stencils through Far::StencilTable::UpdateValues.
  const std::string skin[] = {"skin"};
  const head::Extracted e = head::extract_groups(rig.cage, skin);
  const head::Refined refined = head::refine(e.mesh, static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3f> control(e.mesh.positions.size()), out(static_cast<size_t>(refined.refined_vertices));
  for (auto _ : state) {
    const std::vector<glm::vec3> cage = head::deform_control_cpu(head, std::vector<float>{0.5f, 0.3f}, 0.1f);
    for (size_t i = 0; i < control.size(); ++i) control[i] = Eigen::Vector3f(cage[i].x, cage[i].y, cage[i].z);
    head::apply_stencils_cpu(refined, control, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["refined_vertices"] = static_cast<double>(refined.refined_vertices);
}
BENCHMARK(BM_CpuMorphAndStencils)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_ExrEncode(benchmark::State& state) {
  vk::Context ctx;
  render::Image image = render::render_test_scene(ctx, 1280, 720);
  const auto path = std::filesystem::temp_directory_path() / "speechface-bench.exr";
  for (auto _ : state) render::write_exr(path, image);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ExrEncode)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();

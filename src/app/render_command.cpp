// `speechface render SCENE [--frames A-B] [--out DIR] [--resume]`, and the built-in
// test scene (`--test-scene`) that needs no assets.
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/face_pipeline.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/version.h"
#include "render/render_job.h"
#include "render/test_scene.h"
#include "scene/scene_file.h"

namespace speechface::app {

namespace {
struct RenderOptions {
  std::filesystem::path scene;
  std::string frames;
  std::filesystem::path out;
  bool resume = false;
  bool test_scene = false;
  int width = 640;
  int height = 360;
  int test_frames = 1;
};

void render_test_scene(const RenderOptions& o) {
  const std::filesystem::path out = o.out.empty() ? "out/render" : o.out;
  render::prepare_output_folder(out, o.resume);
  vk::Context ctx;
  for (int f = 0; f < o.test_frames; ++f) {
    if (o.resume && std::filesystem::exists(out / scene::frame_file_name("frame_{:04d}.exr", f))) continue;
    render::Image image = render::render_test_scene(ctx, o.width, o.height, static_cast<float>(f) / 25.0f);
    const std::filesystem::path path = out / scene::frame_file_name("frame_{:04d}.exr", f);
    render::write_exr(path, image,
                      {.metadata = {{"speechface:version", kVersion},
                                    {"speechface:frame", std::to_string(f)},
                                    {"speechface:scene", "builtin:test"},
                                    {"vulkan:device", ctx.info().name},
                                    {"vulkan:driver", ctx.info().driver_name + " " + ctx.info().driver_info}}});
    std::printf("%s\n", path.c_str());
  }
}
}  // namespace

void add_render_command(CLI::App& root) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = root.add_subcommand("render", "Render a scene file to an EXR sequence");
  auto* scene_opt = cmd->add_option("scene", o->scene, "Scene file (TOML, docs/scene-format.md)");
  auto* test_opt = cmd->add_flag("--test-scene", o->test_scene, "Render the built-in test scene (needs no assets)");
  scene_opt->excludes(test_opt);
  cmd->add_option("--frames", o->frames, "Frame range A-B (inclusive) or a single frame N");
  cmd->add_option("--out", o->out, "Output folder (overrides the scene's [output] folder)");
  cmd->add_flag("--resume", o->resume, "Skip frames whose EXR already exists (files are only ever complete)");
  cmd->add_option("--width", o->width, "Test scene: width")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", o->height, "Test scene: height")->check(CLI::Range(1, 16384));
  cmd->add_option("--test-frames", o->test_frames, "Test scene: frame count")->check(CLI::Range(1, 100000));
  cmd->callback([o] {
    if (o->test_scene) return render_test_scene(*o);
    if (o->scene.empty()) throw Error("render: give a scene file (or --test-scene)");
    scene::Scene scene = load_render_scene(o->scene);
    render::RenderJobOptions job;
    if (!o->frames.empty()) {
      const scene::FrameRange r = scene::parse_frame_range(o->frames);
      job.first_frame = r.first;
      job.last_frame = r.last;
    }
    if (!o->out.empty()) job.out = o->out;
    job.resume = o->resume;
    // Audio-driven: the animation is cached beside the frames; --resume reuses it.
    animate_scene_audio(scene, job.out.value_or(scene.output.folder), o->resume);
    solve_scene_shapes(scene, job.out.value_or(scene.output.folder), o->resume);
    install_interrupt_handler();
    const render::RenderJobResult r = render::run_render_job(scene, job);
    std::printf("rendered %d frames (%d skipped) in %.2f s (set-up %.2f s)\n", r.rendered, r.skipped, r.seconds,
                r.setup_seconds);
  });
}

}  // namespace speechface::app

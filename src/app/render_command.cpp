// `speechface render SCENE [--frames A-B] [--out DIR] [--resume]`, and the built-in
// test scene (`--test-scene`) that needs no assets: option parsing and printing around
// production/scene_job.h and render/test_scene.h.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "render/test_scene.h"
#include "scene/scene.h"

namespace speechface::app {

void print_script_warning(const scene::Scene& scene, const production::PreparedScene& prepared) {
  if (!prepared.warning.empty())
    std::fprintf(stderr, "animate: warning: %s: %s\n", scene.animation.file.c_str(), prepared.warning.c_str());
}

void add_render_command(CLI::App& root) {
  struct RenderArgs {
    std::filesystem::path scene, out;
    std::string frames;
    bool resume = false, test_scene = false;
    int width = scene::RenderSettings{}.width;  // the test scene's size: a scene's default
    int height = scene::RenderSettings{}.height;
    int test_frames = 1;
  };
  auto o = std::make_shared<RenderArgs>();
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
    if (o->test_scene)
      return render::render_test_scene_frames(o->out.empty() ? "out/render" : o->out, o->width, o->height,
                                              o->test_frames, o->resume,
                                              [](const std::filesystem::path& p) { std::printf("%s\n", p.c_str()); });
    if (o->scene.empty()) throw Error("render: give a scene file (or --test-scene)");
    const scene::Scene scene = production::load_render_scene(o->scene);
    const render::RenderJobOptions job = render::render_job_options(o->frames, o->out, o->resume);
    const render::RenderJobResult r =
        production::render_scene(scene, job, [](const scene::Scene& s, const production::PreparedScene& p) {
          print_script_warning(s, p);
          install_interrupt_handler();
        }).result;
    std::printf("rendered %d frames (%d skipped) in %.2f s (set-up %.2f s)\n", r.rendered, r.skipped, r.seconds,
                r.setup_seconds);
  });
}

}  // namespace speechface::app

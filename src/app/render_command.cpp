// `speechface render`: for now the built-in test scene to an EXR sequence.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/version.h"
#include "render/test_scene.h"

namespace speechface::app {

namespace {
struct RenderOptions {
  std::filesystem::path out = "out/render";
  int width = 640;
  int height = 360;
  int frames = 1;
  bool test_scene = false;
};
}  // namespace

void add_render_command(CLI::App& root) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = root.add_subcommand("render", "Render a scene to an EXR sequence");
  cmd->add_flag("--test-scene", opts->test_scene, "Render the built-in test scene (needs no assets)")->required();
  cmd->add_option("--out", opts->out, "Output folder")->capture_default_str();
  cmd->add_option("--width", opts->width, "Image width in pixels")->check(CLI::Range(1, 16384))->capture_default_str();
  cmd->add_option("--height", opts->height, "Image height in pixels")->check(CLI::Range(1, 16384))->capture_default_str();
  cmd->add_option("--frames", opts->frames, "Number of frames")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->callback([opts] {
    vk::Context ctx;
    for (int f = 0; f < opts->frames; ++f) {
      render::Image image = render::render_test_scene(ctx, opts->width, opts->height, static_cast<float>(f) / 25.0f);
      char name[64];
      std::snprintf(name, sizeof name, "frame_%04d.exr", f);
      render::write_exr(opts->out / name, image,
                        {.metadata = {{"speechface:version", kVersion},
                                      {"speechface:frame", std::to_string(f)},
                                      {"speechface:scene", "builtin:test"},
                                      {"vulkan:device", ctx.info().name},
                                      {"vulkan:driver", ctx.info().driver_name + " " + ctx.info().driver_info}}});
      std::printf("%s\n", (opts->out / name).c_str());
    }
  });
}

}  // namespace speechface::app

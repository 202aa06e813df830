// `speechface doctor`: which Vulkan device a render would use, and library versions.
#include <Eigen/Core>
#include <glslang/build_info.h>
#include <opensubdiv/version.h>

#include <cstdio>

#include "app/commands.h"
#include "core/version.h"
#include "render/exr.h"
#include "vk/context.h"

namespace speechface::app {

void add_doctor_command(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("doctor", "Show the Vulkan device and library versions in use");
  cmd->callback([] {
    std::printf("speechface    %s\n", kVersion);
    std::printf("OpenImageIO   %s\n", render::openimageio_version().c_str() + sizeof("OpenImageIO"));
    std::printf("OpenSubdiv    %d.%d.%d\n", OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
    std::printf("Eigen         %d.%d.%d\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
    std::printf("glslang       %d.%d.%d (shaders compiled at build time)\n", GLSLANG_VERSION_MAJOR,
                GLSLANG_VERSION_MINOR, GLSLANG_VERSION_PATCH);
    for (const vk::DeviceInfo& d : vk::list_devices())
      std::printf("device        %s [%s] driver %s, %s, Vulkan %s\n", d.name.c_str(), d.type.c_str(),
                  d.driver_name.c_str(), d.driver_info.c_str(), d.api_version_string().c_str());
    vk::Context ctx;  // the same selection a render makes; throws with a clear message if none
    std::printf("would use     %s (driver %s %s)\n", ctx.info().name.c_str(), ctx.info().driver_name.c_str(),
                ctx.info().driver_info.c_str());
  });
}

}  // namespace speechface::app

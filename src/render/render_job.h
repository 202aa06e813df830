// A whole render: scene -> head geometry -> frames on the GPU -> EXR files, with the
// EXR encoding overlapped with the next frame's GPU work.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <optional>
#include <vector>

#include "head/head_geometry.h"
#include "render/head_renderer.h"
#include "scene/scene.h"

namespace speechface::render {

struct RenderJobOptions {
  std::optional<int> first_frame, last_frame;  // override [output]'s range (render-farm chunks)
  std::optional<std::filesystem::path> out;    // override [output] folder
  bool resume = false;                         // skip frames whose complete EXR exists
  int writer_threads = 2;
  bool quiet = false;
};

// `render`'s --frames ("A-B" or "N", scene::parse_frame_range; "": the scene's range), --out
// ("": the scene's folder) and --resume as a job's options.
RenderJobOptions render_job_options(const std::string& frames, const std::filesystem::path& out, bool resume);

struct RenderJobResult {
  int rendered = 0, skipped = 0;
  StageTimings mean_timings;  // per rendered frame
  double seconds = 0.0;        // the whole job
  double setup_seconds = 0.0;  // of which before the first frame: animation, Vulkan, head refinement, pipelines
};

// The head a scene's [head] rig names: a rig.json or an OBJ (head/), or a user's character
// file (character/: glTF, FBX, ...) with the base colours its materials give.
struct SceneHead {
  head::HeadGeometry geometry;
  std::map<std::string, glm::vec3> file_colours;
  bool character = false;  // driven by the animation's ARKit / Oculus shapes, not its PCA weights
};
SceneHead load_scene_head(const std::filesystem::path& rig, int subdivision_level);

// The face state of every frame comes from the scene's animation (file or constant). A
// character rig needs the animation's shapes (scene::Animation::has_shapes).
RenderJobResult run_render_job(const scene::Scene& scene, const RenderJobOptions& options);

// Before any GPU work: creates `folder`, refuses it when it is not writable, and with
// `resume` removes the partial files a killed render left (core/atomic_file.h). Throws Error.
void prepare_output_folder(const std::filesystem::path& folder, bool resume, bool quiet = false);

}  // namespace speechface::render

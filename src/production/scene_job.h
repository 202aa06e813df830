// A scene from its inputs to its frames. A scene may name, instead of an animation, the
// speech it says (audio-driven: pipeline/) and a user's character that moves by ARKit shapes
// (character/, solved by arkit/); render/ only plays an animation that is already there. So
// the steps before the first frame (animate the audio, solve the character's shapes) are
// made here, into files beside the frames, and a render job is complete only from here:
// `render` and every `farm` chunk come through this module, so both make the same files.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

#include "render/render_job.h"
#include "scene/scene.h"

namespace speechface::production {

// scene::load_scene, then what scene/ cannot check without the face model: the
// [animation] method name, against face/synthesis.h's registry (an Error at its file:line).
scene::Scene load_render_scene(const std::filesystem::path& path);

// An audio-driven scene's animation, made once into FOLDER/animation.json at the scene's fps
// (frame n = time n / fps) and set as the scene's animation file; with `reuse` an existing
// one is kept (render --resume, every farm chunk). Returns whether it was made now; a scene
// without audio is left as it is. `warning`, when given, gets why a trusted script was
// aligned although it does not match (pipeline::trusted_script_mismatch), else "".
bool animate_scene_audio(scene::Scene& scene, const std::filesystem::path& folder, bool reuse,
                         std::string* warning = nullptr);

// A character scene's ([head] rig a glTF / FBX) animation with the ARKit / Oculus shapes the
// character moves by: when the animation has none they are solved on [head] arkit_head into
// FOLDER/animation-shapes.json, which becomes the scene's animation; with `reuse` an existing
// one is kept. Returns whether it was made now. A still (no animation file) is left as it is.
bool solve_scene_shapes(scene::Scene& scene, const std::filesystem::path& folder, bool reuse);

// Both steps, in order: what was made now, for the caller to say.
struct PreparedScene {
  bool animated = false;       // FOLDER/animation.json made from the audio
  bool solved_shapes = false;  // FOLDER/animation-shapes.json made for the character
  std::string warning;         // animate_scene_audio's
};
PreparedScene prepare_scene(scene::Scene& scene, const std::filesystem::path& folder, bool reuse);

struct SceneRender {
  PreparedScene prepared;
  render::RenderJobResult result;
};
// prepare_scene into the job's output folder (reusing with --resume), then the frames.
// `before_frames` runs between the two, with the scene as prepared (the app says what was
// made and installs its Ctrl-C handler there: a Ctrl-C while animating ends the process at
// once, one while rendering after the frame in hand).
using PreparedCallback = std::function<void(const scene::Scene&, const PreparedScene&)>;
SceneRender render_scene(scene::Scene scene, const render::RenderJobOptions& job,
                         const PreparedCallback& before_frames = {});

}  // namespace speechface::production

#include "production/scene_job.h"

#include <algorithm>
#include <vector>

#include "arkit/arkit_track.h"
#include "character/character.h"
#include "core/error.h"
#include "core/toml_place.h"
#include "face/synthesis.h"
#include "pipeline/speech_input.h"
#include "scene/animation.h"
#include "scene/scene_file.h"

namespace speechface::production {
namespace fs = std::filesystem;

scene::Scene load_render_scene(const fs::path& path) {
  scene::Scene scene = scene::load_scene(path);
  const std::string& method = scene.animation.method;
  const std::vector<std::string> names = face::method_names();
  if (!method.empty() && std::find(names.begin(), names.end(), method) == names.end())
    throw Error(scene.animation.method_place, "[animation] method: " + expected_one_of(method, names));
  return scene;
}

bool animate_scene_audio(scene::Scene& scene, const fs::path& folder, bool reuse, std::string* warning) {
  if (warning) warning->clear();
  if (scene.animation.audio.empty()) return false;
  scene.animation.file = folder / "animation.json";
  if (reuse && fs::exists(scene.animation.file)) return false;
  const scene::AnimationSettings& a = scene.animation;
  pipeline::AnimateOptions options;
  options.method = a.method;
  options.fps = scene.output.fps;
  options.speaker.adaptation = pipeline::parse_adaptation(a.adapt.empty() ? pipeline::kDefaultAdaptation : a.adapt);
  options.posterior_scale = a.posterior_scale.value_or(pipeline::kDefaultPosteriorScale);
  options.recognizer = pipeline::choose_recognizer(a.recognizer, a.language);
  options.eyes.enabled = a.eyes;
  options.eyes.seed = a.seed;
  options.brows.enabled = a.brows;
  options.brows.seed = a.seed;
  options.script_check.refuse = !a.trust_script;
  const pipeline::AnimationResult result =
      pipeline::animate_speech(a.audio, a.model, a.file, options, pipeline::script_text(a.text, a.text_file), a.language);
  if (warning) *warning = pipeline::trusted_script_mismatch(result);
  return true;
}

bool solve_scene_shapes(scene::Scene& scene, const fs::path& folder, bool reuse) {
  if (!character::is_character_file(scene.head.rig)) return false;
  if (scene.animation.file.empty()) return false;  // a still gives its shapes itself (render says so)
  const fs::path cached = folder / "animation-shapes.json";
  if (reuse && fs::exists(cached)) {
    scene.animation.file = cached;
    return false;
  }
  scene::Animation anim = scene::read_animation(scene.animation.file);
  if (anim.has_shapes) return false;
  if (scene.head.arkit_head.empty())
    throw Error(scene.file.string() + ": [head] rig " + scene.head.rig.filename().string() +
                " is a character: name the head its ARKit shapes are solved on, e.g. arkit_head = \"../assets/head\"");
  // Solved for this character: its own lips bound the lip-parting shapes too (solve_arkit).
  const character::Character driven = character::read_character(scene.head.rig);
  const arkit::ArkitTrack track = arkit::solve_on_head(anim, scene.head.arkit_head, &driven.rig);
  fs::create_directories(folder);
  scene::write_animation_json(cached, arkit::with_shapes(std::move(anim), track));
  scene.animation.file = cached;
  return true;
}

PreparedScene prepare_scene(scene::Scene& scene, const fs::path& folder, bool reuse) {
  PreparedScene p;
  p.animated = animate_scene_audio(scene, folder, reuse, &p.warning);
  p.solved_shapes = solve_scene_shapes(scene, folder, reuse);
  return p;
}

SceneRender render_scene(scene::Scene scene, const render::RenderJobOptions& job,
                         const PreparedCallback& before_frames) {
  SceneRender r;
  // Audio-driven: the animation is cached beside the frames; --resume reuses it.
  r.prepared = prepare_scene(scene, job.out.value_or(scene.output.folder), job.resume);
  if (before_frames) before_frames(scene, r.prepared);
  r.result = render::run_render_job(scene, job);
  return r;
}

}  // namespace speechface::production

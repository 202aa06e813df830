// What the app's commands share around pipeline/: the audio-driven scene's animate step.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/animate.h"
#include "scene/scene.h"

namespace speechface::app {

// scene::load_scene, then what scene/ cannot check without the face model: the
// [animation] method name, against face/synthesis.h's registry (error at its file:line).
scene::Scene load_render_scene(const std::filesystem::path& path);

// `speechface animate`: speech in `wav` -> an ANIM file (what audio-driven scenes run
// before they render). `script`: the text when known (forced alignment), in `language`.
void animate_speech(const std::filesystem::path& wav, const std::filesystem::path& model,
                    const std::filesystem::path& out, pipeline::AnimateOptions options, const std::string& script = "",
                    const std::string& language = "en");

// An audio-driven scene's animation, made once into FOLDER/animation.json at the scene's fps
// (frame n = time n / fps) and set as the scene's animation file; with `reuse`, an existing
// one is kept (render --resume, every farm chunk). Returns whether it was made now. A scene
// without audio is left as it is.
bool animate_scene_audio(scene::Scene& scene, const std::filesystem::path& folder, bool reuse);

// A character scene's ([head] rig a glTF / FBX, character/) animation with the ARKit /
// Oculus shapes the character moves by: when the animation has none they are solved on
// [head] arkit_head (arkit/) into FOLDER/animation-shapes.json, which becomes the scene's
// animation; with `reuse` an existing one is kept. Returns whether it was made now.
bool solve_scene_shapes(scene::Scene& scene, const std::filesystem::path& folder, bool reuse);

// --text / --text-file (or a scene's text / text_file): the script's text, "" when none.
std::string script_text(const std::string& text, const std::filesystem::path& text_file);

// The phones (pipeline::phones_of_text) of `script` (script_text's) for `animate --text` and
// `hmm align --text` of the recording `wav`; an empty or unpronounceable text, or one longer
// than the recording can say (pipeline::check_script_length), is an Error naming --text or
// `text_file` (empty: the script came from --text).
std::vector<std::string> script_phones(const std::string& script, const std::filesystem::path& text_file,
                                       const std::string& language, bool word_pauses, const std::filesystem::path& wav);

}  // namespace speechface::app

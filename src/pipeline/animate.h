// The animate job: speech (a file or its 100 Hz features) -> face weights per video frame.
// The state path comes from free phone recognition (content unknown, the paper's test) or,
// when the script is known, from forced alignment to its phones (pipeline/script.h); every
// frame then looks its (phone, state, context) up in the model's tables, and the 100 Hz
// track is resampled to the video rate without aliasing (face/resample.h). The jaw is left
// to the renderer, which derives it from the weights with the rig (has_jaw = false); the
// eyes get blinks and gaze shifts (pipeline/eye_motion.h) unless the options turn them off.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "face/synthesis.h"
#include "pipeline/brow_motion.h"
#include "pipeline/eye_motion.h"
#include "pipeline/model_folder.h"
#include "pipeline/script.h"
#include "pipeline/speaker.h"
#include "pipeline/uncertain_recognition.h"
#include "scene/animation.h"
#include "words/word_recognizer.h"

namespace speechface::pipeline {

// Below this many feature frames (100 ms) a failed recognition means "too short to say
// anything", and the face stays closed; a longer utterance that fails is a real error.
inline constexpr Eigen::Index kShortAudioFrames = 10;

// Without a script, where the phones come from: PocketSphinx's words, then their phones
// aligned with the model's HMMs as a script's are (speaker-independent, English), or the
// model's own phone loop and bigram (the paper's method; any language).
enum class Recognizer { words, phones };
Recognizer parse_recognizer(const std::string& name);  // "words" | "phones"; throws Error
const char* to_string(Recognizer r);
// Words for English, the phone loop for every other language (PocketSphinx's model is en-us).
Recognizer default_recognizer(const std::string& language);
// `name` ("words" | "phones"; empty: default_recognizer) for `language`; words for another
// language than English is an Error.
Recognizer choose_recognizer(const std::string& name, const std::string& language);

struct AnimateOptions {
  std::string method;  // a face::Method name; empty: the model's selected method (resolve_method)
  double fps = 25;
  // The script's phones (model names, silences allowed), when known: forced alignment instead
  // of recognition. See pipeline/script.h for text -> phones and the mismatch check.
  std::optional<std::vector<std::string>> script_phones;
  ScriptCheckOptions script_check;
  // The script's words (script_words of its text), English only: the mismatch check then
  // also asks PocketSphinx what is said (check_script_words) and, from kMinWordsToJudge words
  // on, the words decide. Empty: the frame check alone (Japanese, or no samples).
  std::vector<std::string> script_words;
  // Without a script: words or phones. The job's own default is the paper's phone loop (any
  // language, any model); `animate` and scenes choose default_recognizer(language).
  Recognizer recognizer = Recognizer::phones;
  words::WordRecognizerOptions words;
  // With the words recogniser: words already heard (another recogniser's, a subtitle file's),
  // used instead of running PocketSphinx.
  std::optional<std::vector<words::RecognizedWord>> heard_words;
  // Speaker adaptation of the recognition (pipeline/speaker.h). With a script, its VTLN warps
  // the features the script is checked and aligned on, and `off` turns the check's MLLR off too.
  SpeakerOptions speaker;
  // Without a script: the face under recognition's uncertainty, with the log scores scaled
  // by this before forward-backward (pipeline/uncertain_recognition.h); 0: the best path alone.
  double posterior_scale = kDefaultPosteriorScale;
  // Blinks and gaze (pipeline/eye_motion.h), on unless switched off.
  EyeMotionOptions eyes;
  // Brow raises on the speech's pitch accents (pipeline/brow_motion.h), on unless switched
  // off; they need the samples (animate_file reads them; `animate` from features alone has none).
  BrowMotionOptions brows;
};

struct AnimationResult {
  scene::Animation animation;
  face::Synthesis synthesis;  // the 100 Hz weights and debug track
  face::Method method = face::Method::psv_mge;
  double duration_s = 0;
  double frame_rate = 100;    // of the debug track
  std::string source;         // "recognised", "words", "script" or "too-short"
  std::vector<words::RecognizedWord> words;  // with the words recogniser: what it heard
  // With the words recogniser: the feature frames where the audio does not follow the heard
  // words (which PocketSphinx was unsure of), so the phone loop's states stand in there.
  std::vector<ScriptCheck::Stretch> loop_stretches;
  ScriptCheck script_check;   // with a script: how well it matched the audio
  std::optional<WordCheck> word_check;  // ... and its words, when they were checked
  std::string adaptation;     // what speaker adaptation did (empty: none asked for)
  // Which HMMs heard the voice: "own" (the face model's) or "many-voices" (SpeechFaceModel::hearing).
  std::string hmms = "own";
};

// The method a job uses: `requested` when given, else the one the model selected by
// cross-validation (face.json "selection"), else psv-mge (models trained before selection).
face::Method resolve_method(const face::FaceModelFile& model, const std::string& requested);

// `where` names the audio in errors. Throws Error.
// `samples` (16 kHz) are needed only for speaker adaptation (VTLN recomputes the features).
AnimationResult animate(const Eigen::MatrixXf& features, double duration_s, const SpeechFaceModel& model,
                        const AnimateOptions& options, const std::string& where, std::span<const float> samples = {});
// Streamed: a long recording is never held as samples, only as its 100 Hz features
// (except with speaker adaptation, which needs the samples).
AnimationResult animate_file(const std::filesystem::path& wav, const SpeechFaceModel& model,
                             const AnimateOptions& options);

// The ANIM file (docs/animation-format.md) with the debug track: JSON with a "debug" key,
// or CSV with the track beside it as OUT.debug.csv. `format` json | csv | "" (by extension).
void write_animation(const std::filesystem::path& out, const AnimationResult& result, std::string format = "");
nlohmann::json debug_json(const AnimationResult& result);
std::string debug_csv(const face::Synthesis& synthesis);

}  // namespace speechface::pipeline

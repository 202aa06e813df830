// `speechface animate WAV --model MODEL --out ANIM`: option parsing and printing around
// pipeline::animate (pipeline/animate.h has the job itself).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "face/synthesis.h"
#include "pipeline/animate.h"
#include "pipeline/speech_input.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

// The job's options bind to pipeline::AnimateOptions (its defaults are the command's); the
// rest is what the command reads or chooses before the job.
struct AnimateArgs {
  fs::path wav, model, out;
  pipeline::AnimateOptions options;
  std::string format;  // json | csv | arkit-csv | arkit-json; empty: from the extension of --out (json otherwise)
  fs::path head = "assets/head";  // the ARKit formats' head (its rig, arkit.json, binding)
  pipeline::ScriptInput script;
  std::string adapt = pipeline::kDefaultAdaptation;
  std::string recognizer;  // words | phones; empty: the language's default
};

void animate(const AnimateArgs& a) {
  const pipeline::SpeechFaceModel model = pipeline::load_model(a.model);
  pipeline::AnimateOptions options = a.options;
  options.speaker.adaptation = pipeline::parse_adaptation(a.adapt);
  options.recognizer = pipeline::choose_recognizer(a.recognizer, a.script.language);
  options.brows.seed = options.eyes.seed;  // --seed: one for the eyes and the brows
  pipeline::set_script(options, a.script, a.wav, model.phones.hmms.pauses);
  const pipeline::AnimationResult result = pipeline::animate_file(a.wav, model, options);
  if (const std::string w = pipeline::trusted_script_mismatch(result); !w.empty())
    std::fprintf(stderr, "animate: warning: %s: %s\n", a.out.c_str(), w.c_str());
  if (a.format.rfind("arkit-", 0) == 0)
    write_arkit_track(a.out, a.format, result.animation, a.head);
  else
    pipeline::write_animation(a.out, result, a.format);
  const auto& c = result.synthesis.level_counts;
  std::printf("%s: %zu frames at %g fps (%.2f s), method %s, %s; 100 Hz lookups: %d psv, %d sv, %d v, %d fallback\n",
              a.out.c_str(), result.animation.frames.size(), options.fps, result.duration_s, face::to_string(result.method),
              result.source.c_str(), c[0], c[1], c[2], c[3]);
  if (!result.adaptation.empty()) std::printf("%s: speaker adaptation: %s\n", a.out.c_str(), result.adaptation.c_str());
  if (options.script_phones && result.script_check.matches)
    std::printf("%s: script matches the audio (worst 0.5 s window: median %.2f nats/frame below recognition)\n",
                a.out.c_str(), result.script_check.worst_gap);
}

}  // namespace

void add_animate_command(CLI::App& root) {
  auto a = std::make_shared<AnimateArgs>();
  CLI::App* cmd = root.add_subcommand("animate", "Speech -> face parameters per video frame (ANIM, JSON or CSV)");
  cmd->add_option("WAV", a->wav, "Speech file (any rate, any channels)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "Model folder from `speechface face train`")->required();
  cmd->add_option("--out", a->out, "Animation file to write")->required();
  cmd->add_option("--method", a->options.method,
                  "Synthesis method (default: the one the model chose by cross-validation):\n" + face::method_help())
      ->check(CLI::IsMember(face::method_names()));
  cmd->add_option("--fps", a->options.fps, "Output frame rate")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  cmd->add_option("--format", a->format,
                  "json or csv (ANIM, default: from --out's extension); arkit-csv (Live Link Face's CSV) or arkit-json: "
                  "ARKit's 52 weights solved on --head (docs/retarget.md)")
      ->check(CLI::IsMember({"json", "csv", "arkit-csv", "arkit-json"}));
  cmd->add_option("--head", a->head, "With --format arkit-*: the head whose ARKit shapes are solved (its rig, arkit.json)")
      ->capture_default_str();
  cmd->add_option("--recognizer", a->recognizer,
                  "Without a script: words (PocketSphinx's English words, their phones aligned with the model; the "
                  "default for --lang en) or phones (the model's phone loop, the paper's method; the default otherwise)")
      ->check(CLI::IsMember({"words", "phones"}));
  cmd->add_option("--text", a->script.text, "The script (what is said): forced alignment instead of recognition");
  cmd->add_option("--text-file", a->script.text_file, "The script from a UTF-8 text file");
  cmd->add_option("--lang", a->script.language, "Language of the script (en, ja)")->check(CLI::IsMember({"en", "ja"}))
      ->capture_default_str();
  cmd->add_flag_callback("--trust-script", [a] { a->options.script_check.refuse = false; },
                         "With a script: align to it even where the check says it does not match the audio (a warning, not an error)");
  cmd->add_flag("--word-pauses,!--no-word-pauses", a->script.word_pauses,
                "With a script: allow a short pause between any two words, not only at punctuation (default on)");
  cmd->add_option("--adapt", a->adapt,
                  "Speaker adaptation of the recognition: on (VTLN + MLLR), vtln, mllr, off (docs/benchmarks.md)")
      ->check(CLI::IsMember(pipeline::adaptation_names()))->capture_default_str();
  cmd->add_option("--posterior-scale", a->options.posterior_scale,
                  "Without a script: each frame's face is the expected one under recognition's posteriors, with the "
                  "log scores scaled by this first (0: the best path alone; docs/benchmarks.md)")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_flag("--eyes,!--no-eyes", a->options.eyes.enabled,
                "Blinks, small gaze shifts and lids that follow the gaze (default on; docs/animation-format.md)");
  cmd->add_flag("--brows,!--no-brows", a->options.brows.enabled,
                "Brow raises on the speech's pitch accents (default on; docs/animation-format.md)");
  cmd->add_option("--seed", a->options.eyes.seed, "Seed of the blinks, gaze shifts and brow raises: the same seed, the same face")
      ->capture_default_str();
  cmd->callback([a, cmd] {
    a->script.text_given = cmd->count("--text") > 0;
    animate(*a);
  });
}

}  // namespace speechface::app

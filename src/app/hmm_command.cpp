// `speechface hmm train | align | recognize`: phone HMMs on real speech (hmm/).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "hmm/labels.h"
#include "hmm/phone_model.h"
#include "pipeline/corpus_speech.h"
#include "pipeline/hmm_jobs.h"
#include "pipeline/script.h"
#include "pipeline/speaker.h"
#include "pipeline/speech_input.h"
#include "words/word_recognizer.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

struct TrainOptions {
  std::vector<fs::path> data;  // several folders train one model (e.g. real speech + a generated corpus)
  fs::path out;
  int mixtures = hmm::TrainingOptions{}.mixtures;
  double min_frames = hmm::TrainingOptions{}.min_frames_per_component;
  int segment_tolerance = hmm::TrainingOptions{}.segment_tolerance;
  int iterations = 6;
  int threads = 0;
  std::string list = "train";
};

struct AlignOptions {
  fs::path model, data, out;
  std::string list = "train";
  int threads = 0;
  std::string level = "state";
  // Script mode: one recording and its text instead of a labelled corpus.
  std::vector<fs::path> wavs;
  std::string text;
  fs::path text_file;
  std::string language = "en";
  bool word_pauses = pipeline::kDefaultWordPauses;
  bool trust_script = false;
  bool frame_times = false;
  bool text_given = false;  // --text was on the command line, even as ""
};

struct BoundariesOptions {
  fs::path model, data;
  std::string list = "train";
  int threads = 0;
};

struct RecognizeOptions {
  fs::path model, out;
  std::vector<fs::path> wavs;
  std::string level = "state";
  std::optional<double> lm_scale, insertion_penalty;
  std::string adapt = "off";
  double adapt_ridge = hmm::AdaptationOptions{}.ridge_frames;
  bool frame_times = false;
  std::string recognizer = "phones";
};

struct AdaptOptions {
  fs::path model, data, out;
  std::vector<fs::path> wavs;
  std::string list = "train";
  double ridge = hmm::AdaptationOptions{}.ridge_frames;
  int threads = 0;
};

void train(const TrainOptions& o) {
  const pipeline::TrainingSpeech speech =
      pipeline::read_training_speech(o.data, o.list, o.threads, [](const fs::path& dir, size_t utterances) {
        std::fprintf(stderr, "reading %zu utterances from %s\n", utterances, dir.c_str());
      });
  hmm::RecipeOptions recipe;
  recipe.training.mixtures = o.mixtures;
  recipe.training.min_frames_per_component = o.min_frames;
  recipe.training.segment_tolerance = o.segment_tolerance;
  recipe.training.iterations = o.iterations;
  recipe.training.threads = o.threads;
  // One progress step per Baum-Welch iteration (the note carries the likelihood); the
  // recipe says how many it will make.
  Progress progress("hmm train", static_cast<size_t>(hmm::recipe_steps(speech.utterances, recipe)), "iterations");
  recipe.training.progress = [&](const hmm::IterationReport& r) {
    char note[160];
    std::snprintf(note, sizeof note, "%s, %d mix, iteration %d/%d: log-likelihood/frame %.3f (%.1f s)", r.stage.c_str(),
                  r.mixtures, r.iteration, r.iterations, r.log_likelihood_per_frame, r.seconds);
    progress.advance(1, note);
  };
  recipe.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const pipeline::TrainedHmms trained = pipeline::train_hmms(speech, o.data, recipe, o.threads);
  progress.finish();
  if (const auto& check = trained.script_check) {
    for (const std::string& why : check->skipped)
      std::fprintf(stderr, "hmm train: warning: the script check's calibration left out %s\n", why.c_str());
    std::fprintf(stderr,
                 "script check calibrated on %d held-out utterances with their own labels: largest gap %.2f (mean, %d "
                 "adapted) / %.2f (window) nats/frame -> limits %.2f / %.2f; with another's labels at least %.2f / %.2f\n",
                 check->utterances, check->own_mean_max, check->adapted, check->own_window_max, check->max_mean_gap,
                 check->max_window_gap, check->wrong_mean_min, check->wrong_window_min);
  }
  hmm::save_phone_model(o.out, trained.model);
  std::printf("%s: %d phone models, %d mixtures, LM scale %.1f, insertion penalty %.1f\n", o.out.c_str(),
              trained.model.hmms.model_count(), o.mixtures, trained.model.decode.lm_scale,
              trained.model.decode.insertion_penalty);
}

// One speaker's recordings -> an adapted model folder (the face model beside it is kept).
void adapt(const AdaptOptions& o) {
  const std::vector<hmm::TrainingUtterance> speech = pipeline::speaker_speech(o.data, o.list, o.wavs, o.threads);
  const hmm::PhoneModel model = hmm::load_phone_model(o.model);
  hmm::AdaptationOptions options;
  options.ridge_frames = o.ridge;
  hmm::AdaptationReport report;
  const hmm::PhoneModel adapted = pipeline::adapt_to_speaker(model, speech, options, &report);
  if (!report.adapted) throw Error("hmm adapt: not adapted: " + report.reason + " (nothing written)");
  hmm::save_phone_model(o.out, adapted);
  if (fs::exists(o.model / "face.json") && !fs::equivalent(o.model, o.out))
    fs::copy_file(o.model / "face.json", o.out / "face.json", fs::copy_options::overwrite_existing);
  std::printf("%s: means adapted (%s) on %ld frames of %zu recordings: log-likelihood/frame %.2f -> %.2f\n",
              o.out.c_str(), o.data.empty() ? "unsupervised" : "supervised", report.frames, speech.size(),
              report.log_likelihood_before, report.log_likelihood_after);
}

// `hmm align --text`: one recording against its script, with the same mismatch check as
// `animate --text`.
void align_script(const AlignOptions& o, const hmm::PhoneModel& own) {
  if (!o.data.empty()) throw Error("hmm align: give --data (a labelled corpus) or --text/--text-file with a WAV, not both");
  if (o.wavs.size() != 1) throw Error("hmm align --text: give exactly one WAV (the recording the script belongs to)");
  const fs::path& wav = o.wavs.front();
  const std::string script = pipeline::script_text(o.text, o.text_file);
  const std::optional<hmm::PhoneModel> many_voices = hmm::load_many_voices(o.model, own);
  pipeline::ScriptCheckOptions check;
  check.refuse = !o.trust_script;
  // As animate --text: English scripts are checked word by word too.
  const pipeline::RecordingAlignment r = pipeline::align_recording(
      own, many_voices, wav, pipeline::script_phones(script, o.text_file, o.language, o.word_pauses, wav, own.hmms.pauses),
      o.language == "en" ? pipeline::script_words(script) : std::vector<std::string>{}, check);
  if (!r.aligned.check.matches)
    std::fprintf(stderr, "hmm align: warning: %s: the script does not match the audio from %.2f s on; aligned to it "
                 "anyway (--trust-script)\n", wav.c_str(), r.aligned.check.parting_time_s());
  const fs::path lab = o.out / (wav.stem().string() + ".lab");
  hmm::write_htk_lab(lab, pipeline::path_labels(*r.hmms, r.aligned.path, o.level == "state", o.frame_times));
  std::printf("%s (script check: mean gap %.2f, worst window %.2f nats/frame; speaker adaptation: %s)\n", lab.c_str(),
              r.aligned.check.mean_gap, r.aligned.check.worst_gap, pipeline::mllr_note(r.aligned.mllr).c_str());
}

void align(const AlignOptions& o) {
  const hmm::PhoneModel model = hmm::load_phone_model(o.model);
  if (o.text_given || !o.text_file.empty()) return align_script(o, model);
  if (o.data.empty()) throw Error("hmm align: give --data (a labelled corpus) or --text/--text-file with a WAV");
  if (!o.wavs.empty()) throw Error("hmm align: WAV files are aligned with --text or --text-file; a corpus with --data");
  std::optional<Progress> progress;
  pipeline::align_folder(model, o.data, o.list, o.out, o.level == "state", o.frame_times, o.threads, [&](size_t, size_t of) {
    if (!progress) progress.emplace("hmm align", of, "utterances");
    progress->advance();
  });
}

void recognize(const RecognizeOptions& o) {
  std::optional<words::WordRecognizer> words;
  std::optional<hmm::PhoneModel> model, many_voices;
  if (o.recognizer == "words") {
    words.emplace();
  } else {
    model = hmm::load_phone_model(o.model);
    many_voices = hmm::load_many_voices(o.model, *model);
    for (hmm::PhoneModel* m : {&*model, many_voices ? &*many_voices : nullptr}) {
      if (m && o.lm_scale) m->decode.lm_scale = *o.lm_scale;
      if (m && o.insertion_penalty) m->decode.insertion_penalty = *o.insertion_penalty;
    }
  }
  std::optional<pipeline::SpeakerOptions> speaker;
  if (o.adapt != "off") {
    speaker.emplace();
    speaker->adaptation = pipeline::parse_adaptation(o.adapt);
    speaker->mllr.ridge_frames = o.adapt_ridge;
  }
  for (const fs::path& wav : o.wavs) {
    const fs::path lab = o.out / (wav.stem().string() + ".lab");
    if (words) {
      write_file_atomic(lab, pipeline::word_label_text(*words, wav));
    } else {
      const pipeline::Recognition r = pipeline::recognize_recording(*model, many_voices, wav, speaker);
      if (many_voices)
        std::fprintf(stderr, "hmm recognize: %s: heard by the %s HMMs\n", wav.c_str(),
                     r.hmms == &*model ? "model's own" : hmm::kManyVoicesFolder);
      if (!r.adaptation.empty()) std::fprintf(stderr, "hmm recognize: %s: %s\n", wav.c_str(), r.adaptation.c_str());
      hmm::write_htk_lab(lab, pipeline::path_labels(*r.hmms, r.path, o.level == "state", o.frame_times));
    }
    std::printf("%s\n", lab.c_str());
  }
}

}  // namespace

void add_hmm_commands(CLI::App& hmm) {
  auto t = std::make_shared<TrainOptions>();
  CLI::App* train_cmd = hmm.add_subcommand("train", "Train phone HMMs (flat start or from timed labels) and a phone bigram");
  train_cmd->add_option("--data", t->data, "Corpus folder (corpus.toml) or wav/ + phones/ folder; repeat to train on several")
      ->required();
  train_cmd->add_option("--out", t->out, "Model folder to write")->required();
  train_cmd->add_option("--mixtures", t->mixtures, "Most Gaussians per state")->check(CLI::Range(1, 256))->capture_default_str();
  train_cmd->add_option("--min-frames-per-component", t->min_frames,
                        "A state splits only while each Gaussian keeps this many training frames (0: always)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  train_cmd->add_option("--segment-tolerance", t->segment_tolerance,
                        "Timed labels: frames a phone's states may stray outside its labelled segment (-1: free)")
      ->check(CLI::Range(-1, 1000))
      ->capture_default_str();
  train_cmd->add_option("--iterations", t->iterations, "Baum-Welch iterations per mixture stage")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  train_cmd->add_option("--threads", t->threads, "E-step threads (0: all cores)")->check(CLI::Range(0, 1024));
  train_cmd->add_option("--list", t->list, "Corpus list to train on: train or test")->capture_default_str();
  train_cmd->callback([t] { train(*t); });

  auto a = std::make_shared<AlignOptions>();
  CLI::App* align_cmd = hmm.add_subcommand(
      "align", "Forced alignment to .lab files: every utterance of a labelled corpus, or one WAV to its script");
  align_cmd->add_option("--model", a->model, "Model folder from `hmm train`")->required();
  align_cmd->add_option("--data", a->data, "Corpus folder or wav/ + phones/ folder");
  align_cmd->add_option("--out", a->out, "Folder for NAME.lab")->required();
  align_cmd->add_option("--list", a->list, "Corpus list to align: train or test")->capture_default_str();
  align_cmd->add_option("--threads", a->threads, "Feature threads (0: all cores)")->check(CLI::Range(0, 1024));
  align_cmd->add_option("--level", a->level, "Label level")->check(CLI::IsMember({"state", "phone"}))->capture_default_str();
  align_cmd->add_option("--text", a->text, "The script of the one WAV given (what is said)");
  align_cmd->add_option("--text-file", a->text_file, "The script from a UTF-8 text file");
  align_cmd->add_option("--lang", a->language, "Language of the script (en, ja)")
      ->check(CLI::IsMember({"en", "ja"}))
      ->capture_default_str();
  align_cmd->add_flag("--trust-script", a->trust_script,
                      "With --text: write the alignment even where the check says the script does not match (a warning)");
  align_cmd->add_flag("--word-pauses,!--no-word-pauses", a->word_pauses,
                      "Allow a short pause between any two words, not only at punctuation (default on)");
  align_cmd->add_flag("--frame-times", a->frame_times,
                      "Label times at the frames' own boundaries, without the phone-start offsets the model learnt from timed labels (boundaries.json)");
  align_cmd->add_option("wav", a->wavs, "With --text: the recording")->check(CLI::ExistingFile);
  align_cmd->callback([a, align_cmd] {
    a->text_given = align_cmd->count("--text") > 0;
    align(*a);
  });

  auto d = std::make_shared<AdaptOptions>();
  CLI::App* adapt_cmd = hmm.add_subcommand("adapt", "MLLR speaker adaptation of a model to one speaker's recordings");
  adapt_cmd->add_option("--model", d->model, "Model folder (from `hmm train` or `face train`)")->required();
  adapt_cmd->add_option("--data", d->data, "The speaker's corpus folder or wav/ + phones/ folder (supervised)");
  adapt_cmd->add_option("--out", d->out, "Adapted model folder to write")->required();
  adapt_cmd->add_option("--list", d->list, "Corpus list to use: train or test")->capture_default_str();
  adapt_cmd->add_option("--ridge", d->ridge, "Prior of the transform towards identity, in frames")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  adapt_cmd->add_option("--threads", d->threads, "Feature threads (0: all cores)")->check(CLI::Range(0, 1024));
  adapt_cmd->add_option("wavs", d->wavs, "The speaker's recordings without labels (unsupervised)")->check(CLI::ExistingFile);
  adapt_cmd->callback([d] { adapt(*d); });

  auto b = std::make_shared<BoundariesOptions>();
  CLI::App* bound_cmd = hmm.add_subcommand(
      "boundaries", "Learn a model's phone-start offsets from a corpus with timed labels: MODEL/boundaries.json, HMMs unchanged");
  bound_cmd->add_option("--model", b->model, "Model folder (from `hmm train` or `face train`)")->required();
  bound_cmd->add_option("--data", b->data, "Corpus folder whose labels carry times")->required();
  bound_cmd->add_option("--list", b->list, "Corpus list to learn from: train or test")->capture_default_str();
  bound_cmd->add_option("--threads", b->threads, "Threads (0: all cores)")->check(CLI::Range(0, 1024));
  bound_cmd->callback([b] {
    const pipeline::LearntBoundaries learnt = pipeline::learn_boundaries(b->model, b->data, b->list, b->threads);
    std::printf("%s (from %s): %s\n", learnt.file.c_str(), b->data.c_str(), learnt.summary.c_str());
  });

  auto r = std::make_shared<RecognizeOptions>();
  CLI::App* rec_cmd = hmm.add_subcommand("recognize", "Free phone recognition (content unknown) to .lab files");
  rec_cmd->add_option("--model", r->model, "Model folder from `hmm train` (not used by --recognizer words)");
  rec_cmd->add_option("--recognizer", r->recognizer,
                      "phones (the model's phone loop) or words (PocketSphinx's English words, word-level labels)")
      ->check(CLI::IsMember({"phones", "words"}))
      ->capture_default_str();
  rec_cmd->add_option("--out", r->out, "Folder for NAME.lab")->required();
  rec_cmd->add_option("--level", r->level, "Label level")->check(CLI::IsMember({"state", "phone"}))->capture_default_str();
  rec_cmd->add_option("--lm-scale", r->lm_scale, "Override the model's tuned LM scale")->check(CLI::Range(0.0, 100.0));
  rec_cmd->add_option("--insertion-penalty", r->insertion_penalty, "Override the model's tuned insertion penalty");
  rec_cmd->add_option("--adapt", r->adapt, "Unsupervised speaker adaptation: vtln (filterbank warp), mllr (mean transform), on (both), off")
      ->check(CLI::IsMember(pipeline::adaptation_names()))
      ->capture_default_str();
  rec_cmd->add_option("--adapt-ridge", r->adapt_ridge, "Prior of the MLLR transform towards identity, in frames")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  rec_cmd->add_flag("--frame-times", r->frame_times,
                    "Label times at the frames' own boundaries, without the phone-start offsets the model learnt from timed labels (boundaries.json)");
  rec_cmd->add_option("wavs", r->wavs, "Speech files")->required()->check(CLI::ExistingFile);
  rec_cmd->callback([r] {
    if (r->recognizer == "phones" && r->model.empty()) throw Error("hmm recognize: --model is required for --recognizer phones");
    recognize(*r);
  });
}

}  // namespace speechface::app

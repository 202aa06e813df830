// `speechface hmm train | align | recognize`: phone HMMs on real speech (hmm/).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "hmm/phone_model.h"
#include "pipeline/hmm_jobs.h"
#include "pipeline/speaker.h"
#include "pipeline/speech_input.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

// The options several hmm commands share, spelled once.
struct FolderArgs {
  fs::path model, data, out;
  std::string list = "train";
  int threads = 0;
};
struct LabelArgs {
  std::string level = "state";
  bool frame_times = false;
  bool states() const { return level == "state"; }
};

void add_list_and_threads(CLI::App* cmd, FolderArgs& f, const std::string& use, const std::string& threads) {
  cmd->add_option("--list", f.list, "Corpus list to " + use + ": train or test")->capture_default_str();
  add_threads_option(cmd, f.threads, threads);
}

void add_label_options(CLI::App* cmd, LabelArgs& l) {
  cmd->add_option("--level", l.level, "Label level")->check(CLI::IsMember({"state", "phone"}))->capture_default_str();
  cmd->add_flag("--frame-times", l.frame_times,
                "Label times at the frames' own boundaries, without the phone-start offsets the model learnt from timed "
                "labels (boundaries.json)");
}

struct TrainArgs {
  std::vector<fs::path> data;  // several folders train one model (e.g. real speech + a generated corpus)
  FolderArgs folder;
  hmm::RecipeOptions recipe;
};

struct AlignArgs {
  FolderArgs folder;
  LabelArgs labels;
  // Script mode: one recording and its text instead of a labelled corpus.
  std::vector<fs::path> wavs;
  pipeline::ScriptInput script;
  pipeline::ScriptCheckOptions check;
};

struct RecognizeArgs {
  fs::path model, out;
  std::vector<fs::path> wavs;
  LabelArgs labels;
  std::optional<double> lm_scale, insertion_penalty;
  std::string adapt = "off";
  hmm::AdaptationOptions mllr;
  std::string recognizer = "phones";
};

struct AdaptArgs {
  FolderArgs folder;
  std::vector<fs::path> wavs;
  hmm::AdaptationOptions mllr;
};

void train(TrainArgs& a) {
  const pipeline::TrainingSpeech speech =
      pipeline::read_training_speech(a.data, a.folder.list, a.folder.threads, [](const fs::path& dir, size_t utterances) {
        std::fprintf(stderr, "reading %zu utterances from %s\n", utterances, dir.c_str());
      });
  // One progress step per Baum-Welch iteration (the note carries the likelihood); the
  // recipe says how many it will make.
  Progress progress("hmm train", static_cast<size_t>(hmm::recipe_steps(speech.utterances, a.recipe)), "iterations");
  a.recipe.training.progress = [&](const hmm::IterationReport& r) { progress.advance(1, r.summary()); };
  a.recipe.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const pipeline::TrainedHmms trained = pipeline::train_hmms(speech, a.data, a.recipe, a.folder.threads);
  progress.finish();
  if (const auto& check = trained.script_check) {
    for (const std::string& why : check->skipped)
      std::fprintf(stderr, "hmm train: warning: the script check's calibration left out %s\n", why.c_str());
    std::fprintf(stderr, "%s\n", check->summary().c_str());
  }
  hmm::save_phone_model(a.folder.out, trained.model);
  std::printf("%s: %d phone models, %d mixtures, LM scale %.1f, insertion penalty %.1f\n", a.folder.out.c_str(),
              trained.model.hmms.model_count(), a.recipe.training.mixtures, trained.model.decode.lm_scale,
              trained.model.decode.insertion_penalty);
}

// One speaker's recordings -> an adapted model folder (the face model beside it is kept).
void adapt(const AdaptArgs& a) {
  const FolderArgs& f = a.folder;
  const std::vector<hmm::TrainingUtterance> speech = pipeline::speaker_speech(f.data, f.list, a.wavs, f.threads);
  const hmm::AdaptationReport report = pipeline::adapt_model_folder(f.model, speech, a.mllr, f.out);
  std::printf("%s: means adapted (%s) on %ld frames of %zu recordings: log-likelihood/frame %.2f -> %.2f\n",
              f.out.c_str(), f.data.empty() ? "unsupervised" : "supervised", report.frames, speech.size(),
              report.log_likelihood_before, report.log_likelihood_after);
}

// `hmm align --text`: one recording against its script, with the same mismatch check as
// `animate --text`.
void align_script(const AlignArgs& a, const hmm::PhoneModel& own) {
  if (!a.folder.data.empty())
    throw Error("hmm align: give --data (a labelled corpus) or --text/--text-file with a WAV, not both");
  if (a.wavs.size() != 1) throw Error("hmm align --text: give exactly one WAV (the recording the script belongs to)");
  const fs::path& wav = a.wavs.front();
  const pipeline::RecordingAlignment r = pipeline::align_recording(own, hmm::load_many_voices(a.folder.model, own), wav,
                                                                   a.script, a.check, a.folder.out, a.labels.states(),
                                                                   a.labels.frame_times);
  if (!r.aligned.check.matches)
    std::fprintf(stderr, "hmm align: warning: %s: the script does not match the audio from %.2f s on; aligned to it "
                 "anyway (--trust-script)\n", wav.c_str(), r.aligned.check.parting_time_s());
  std::printf("%s (script check: mean gap %.2f, worst window %.2f nats/frame; speaker adaptation: %s)\n", r.lab.c_str(),
              r.aligned.check.mean_gap, r.aligned.check.worst_gap, r.adaptation.c_str());
}

void align(const AlignArgs& a) {
  const FolderArgs& f = a.folder;
  const hmm::PhoneModel model = hmm::load_phone_model(f.model);
  if (a.script.given()) return align_script(a, model);
  if (f.data.empty()) throw Error("hmm align: give --data (a labelled corpus) or --text/--text-file with a WAV");
  if (!a.wavs.empty()) throw Error("hmm align: WAV files are aligned with --text or --text-file; a corpus with --data");
  std::optional<Progress> progress;
  pipeline::align_folder(model, f.data, f.list, f.out, a.labels.states(), a.labels.frame_times, f.threads,
                         [&](size_t, size_t of) {
                           if (!progress) progress.emplace("hmm align", of, "utterances");
                           progress->advance();
                         });
}

void recognize(const RecognizeArgs& a) {
  pipeline::RecognizeJob job{.states = a.labels.states(), .frame_times = a.labels.frame_times};
  if (a.recognizer == "phones" && a.model.empty()) throw Error("hmm recognize: --model is required for --recognizer phones");
  if (a.recognizer == "phones") job.models = pipeline::load_recognition_models(a.model, a.lm_scale, a.insertion_penalty);
  if (a.adapt != "off") job.speaker = pipeline::SpeakerOptions{.adaptation = pipeline::parse_adaptation(a.adapt), .mllr = a.mllr};
  pipeline::recognize_to_labels(job, a.wavs, a.out, [](const fs::path& wav, const fs::path& lab, const auto& notes) {
    for (const std::string& note : notes) std::fprintf(stderr, "hmm recognize: %s: %s\n", wav.c_str(), note.c_str());
    std::printf("%s\n", lab.c_str());
  });
}

}  // namespace

void add_hmm_commands(CLI::App& hmm) {
  auto t = std::make_shared<TrainArgs>();
  hmm::TrainingOptions& training = t->recipe.training;
  CLI::App* train_cmd = hmm.add_subcommand("train", "Train phone HMMs (flat start or from timed labels) and a phone bigram");
  train_cmd->add_option("--data", t->data, "Corpus folder (corpus.toml) or wav/ + phones/ folder; repeat to train on several")
      ->required();
  train_cmd->add_option("--out", t->folder.out, "Model folder to write")->required();
  train_cmd->add_option("--mixtures", training.mixtures, "Most Gaussians per state")->check(CLI::Range(1, 256))->capture_default_str();
  train_cmd->add_option("--min-frames-per-component", training.min_frames_per_component,
                        "A state splits only while each Gaussian keeps this many training frames (0: always)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  train_cmd->add_option("--segment-tolerance", training.segment_tolerance,
                        "Timed labels: frames a phone's states may stray outside its labelled segment (-1: free)")
      ->check(CLI::Range(-1, 1000))->capture_default_str();
  train_cmd->add_option("--iterations", training.iterations, "Baum-Welch iterations per mixture stage")
      ->check(CLI::Range(1, 100))->capture_default_str();
  add_list_and_threads(train_cmd, t->folder, "train on", "E-step threads");
  train_cmd->callback([t] { train(*t); });

  auto a = std::make_shared<AlignArgs>();
  CLI::App* align_cmd = hmm.add_subcommand(
      "align", "Forced alignment to .lab files: every utterance of a labelled corpus, or one WAV to its script");
  align_cmd->add_option("--model", a->folder.model, "Model folder from `hmm train`")->required();
  align_cmd->add_option("--data", a->folder.data, "Corpus folder or wav/ + phones/ folder");
  align_cmd->add_option("--out", a->folder.out, "Folder for NAME.lab")->required();
  add_list_and_threads(align_cmd, a->folder, "align", "Feature threads");
  add_label_options(align_cmd, a->labels);
  align_cmd->add_option("--text", a->script.text, "The script of the one WAV given (what is said)");
  align_cmd->add_option("--text-file", a->script.text_file, "The script from a UTF-8 text file");
  align_cmd->add_option("--lang", a->script.language, "Language of the script (en, ja)")
      ->check(CLI::IsMember({"en", "ja"}))->capture_default_str();
  align_cmd->add_flag_callback("--trust-script", [a] { a->check.refuse = false; },
                               "With --text: write the alignment even where the check says the script does not match (a warning)");
  align_cmd->add_flag("--word-pauses,!--no-word-pauses", a->script.word_pauses,
                      "Allow a short pause between any two words, not only at punctuation (default on)");
  align_cmd->add_option("wav", a->wavs, "With --text: the recording")->check(CLI::ExistingFile);
  align_cmd->callback([a, align_cmd] {
    a->script.text_given = align_cmd->count("--text") > 0;
    align(*a);
  });

  auto d = std::make_shared<AdaptArgs>();
  CLI::App* adapt_cmd = hmm.add_subcommand("adapt", "MLLR speaker adaptation of a model to one speaker's recordings");
  adapt_cmd->add_option("--model", d->folder.model, "Model folder (from `hmm train` or `face train`)")->required();
  adapt_cmd->add_option("--data", d->folder.data, "The speaker's corpus folder or wav/ + phones/ folder (supervised)");
  adapt_cmd->add_option("--out", d->folder.out, "Adapted model folder to write")->required();
  add_list_and_threads(adapt_cmd, d->folder, "use", "Feature threads");
  adapt_cmd->add_option("--ridge", d->mllr.ridge_frames, "Prior of the transform towards identity, in frames")
      ->check(CLI::PositiveNumber)->capture_default_str();
  adapt_cmd->add_option("wavs", d->wavs, "The speaker's recordings without labels (unsupervised)")->check(CLI::ExistingFile);
  adapt_cmd->callback([d] { adapt(*d); });

  auto b = std::make_shared<FolderArgs>();
  CLI::App* bound_cmd = hmm.add_subcommand(
      "boundaries", "Learn a model's phone-start offsets from a corpus with timed labels: MODEL/boundaries.json, HMMs unchanged");
  bound_cmd->add_option("--model", b->model, "Model folder (from `hmm train` or `face train`)")->required();
  bound_cmd->add_option("--data", b->data, "Corpus folder whose labels carry times")->required();
  add_list_and_threads(bound_cmd, *b, "learn from", "Threads");
  bound_cmd->callback([b] {
    const pipeline::LearntBoundaries learnt = pipeline::learn_boundaries(b->model, b->data, b->list, b->threads);
    std::printf("%s (from %s): %s\n", learnt.file.c_str(), b->data.c_str(), learnt.summary.c_str());
  });

  auto r = std::make_shared<RecognizeArgs>();
  CLI::App* rec_cmd = hmm.add_subcommand("recognize", "Free phone recognition (content unknown) to .lab files");
  rec_cmd->add_option("--model", r->model, "Model folder from `hmm train` (not used by --recognizer words)");
  rec_cmd->add_option("--recognizer", r->recognizer,
                      "phones (the model's phone loop) or words (PocketSphinx's English words, word-level labels)")
      ->check(CLI::IsMember({"phones", "words"}))->capture_default_str();
  rec_cmd->add_option("--out", r->out, "Folder for NAME.lab")->required();
  add_label_options(rec_cmd, r->labels);
  rec_cmd->add_option("--lm-scale", r->lm_scale, "Override the model's tuned LM scale")->check(CLI::Range(0.0, 100.0));
  rec_cmd->add_option("--insertion-penalty", r->insertion_penalty, "Override the model's tuned insertion penalty");
  rec_cmd->add_option("--adapt", r->adapt, "Unsupervised speaker adaptation: vtln (filterbank warp), mllr (mean transform), on (both), off")
      ->check(CLI::IsMember(pipeline::adaptation_names()))->capture_default_str();
  rec_cmd->add_option("--adapt-ridge", r->mllr.ridge_frames, "Prior of the MLLR transform towards identity, in frames")
      ->check(CLI::PositiveNumber)->capture_default_str();
  rec_cmd->add_option("wavs", r->wavs, "Speech files")->required()->check(CLI::ExistingFile);
  rec_cmd->callback([r] { recognize(*r); });
}

}  // namespace speechface::app

// `speechface hmm train | align | recognize`: phone HMMs on real speech (hmm/).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <iterator>
#include <optional>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "audio/audio.h"
#include "audio/features.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "words/word_recognizer.h"
#include "core/progress.h"
#include "hmm/labels.h"
#include "hmm/phone_model.h"
#include "hmm/training_data.h"
#include "app/face_pipeline.h"
#include "pipeline/corpus_speech.h"
#include "pipeline/script.h"
#include "pipeline/speaker.h"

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

// The labels of a path, phone starts moved by the model's learnt offsets unless --frame-times.
std::vector<hmm::Label> path_labels(const hmm::PhoneModel& model, const hmm::DecodedPath& path,
                                    const std::string& level, bool frame_times) {
  return hmm::path_labels(model.hmms, path, level == "state", frame_times ? hmm::BoundaryOffsets{} : model.boundaries);
}

void train(const TrainOptions& o) {
  std::vector<hmm::TrainingUtterance> data;
  std::vector<std::string> silence_phones;
  for (const fs::path& dir : o.data) {
    const hmm::UtteranceFiles folder = pipeline::find_speech(dir, o.list);
    if (!silence_phones.empty() && folder.silence_phones != silence_phones)
      throw Error(dir.string() + ": its silence phones differ from those of " + o.data.front().string() +
                  " (corpus.toml silence_phones); one model needs one silence set");
    silence_phones = folder.silence_phones;
    std::fprintf(stderr, "reading %zu utterances from %s\n", folder.names.size(), dir.c_str());
    std::vector<hmm::TrainingUtterance> part = hmm::load_utterances(folder, o.threads);
    data.insert(data.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  hmm::RecipeOptions recipe;
  recipe.training.mixtures = o.mixtures;
  recipe.training.min_frames_per_component = o.min_frames;
  recipe.training.segment_tolerance = o.segment_tolerance;
  recipe.training.iterations = o.iterations;
  recipe.training.threads = o.threads;
  recipe.training.pauses = PauseNames::from_silence_phones(silence_phones);
  // One progress step per Baum-Welch iteration (the note carries the likelihood); the
  // recipe says how many it will make.
  Progress progress("hmm train", static_cast<size_t>(hmm::recipe_steps(data, recipe)), "iterations");
  recipe.training.progress = [&](const hmm::IterationReport& r) {
    char note[160];
    std::snprintf(note, sizeof note, "%s, %d mix, iteration %d/%d: log-likelihood/frame %.3f (%.1f s)", r.stage.c_str(),
                  r.mixtures, r.iteration, r.iterations, r.log_likelihood_per_frame, r.seconds);
    progress.advance(1, note);
  };
  recipe.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  // The script check's limits for this model (animate --text, hmm align --text), from
  // speech the model has not been trained on.
  std::optional<pipeline::ScriptCheckCalibration> check;
  recipe.on_heldout = [&](const hmm::PhoneModel& tuned, const std::vector<hmm::TrainingUtterance>& heldout) {
    check = pipeline::calibrate_script_check(tuned, heldout, o.threads);
  };
  hmm::PhoneModel model = hmm::train_phone_model(data, recipe);
  progress.finish();
  nlohmann::json sources = nlohmann::json::array();
  for (const fs::path& dir : o.data) sources.push_back(fs::absolute(dir).lexically_normal().string());
  model.info["data"] = sources.size() == 1 ? sources[0] : sources;
  if (check) {
    model.info["script_check"] = check->to_json();
    for (const std::string& why : check->skipped)
      std::fprintf(stderr, "hmm train: warning: the script check's calibration left out %s\n", why.c_str());
    std::fprintf(stderr,
                 "script check calibrated on %d held-out utterances with their own labels: largest gap %.2f (mean, %d "
                 "adapted) / %.2f (window) nats/frame -> limits %.2f / %.2f; with another's labels at least %.2f / %.2f\n",
                 check->utterances, check->own_mean_max, check->adapted, check->own_window_max, check->max_mean_gap,
                 check->max_window_gap, check->wrong_mean_min, check->wrong_window_min);
  }
  hmm::save_phone_model(o.out, model);
  std::printf("%s: %d phone models, %d mixtures, LM scale %.1f, insertion penalty %.1f\n", o.out.c_str(),
              model.hmms.model_count(), o.mixtures, model.decode.lm_scale, model.decode.insertion_penalty);
}

// One speaker's recordings -> an adapted model folder (the face model beside it is kept).
void adapt(const AdaptOptions& o) {
  if (o.data.empty() == o.wavs.empty()) throw Error("hmm adapt: give --data DIR (with labels) or WAV files, not both");
  const hmm::PhoneModel model = hmm::load_phone_model(o.model);
  std::vector<hmm::TrainingUtterance> speech;
  if (!o.data.empty()) {
    speech = hmm::load_utterances(pipeline::find_speech(o.data, o.list), o.threads);
  } else {
    for (const fs::path& wav : o.wavs) speech.push_back({wav.stem().string(), audio::read_features(wav).features, {}, {}});
  }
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

// `hmm align --text`: one recording against its script (espeak-ng's phones of the text),
// with the same mismatch check as `animate --text`.
void align_script(const AlignOptions& o, const hmm::PhoneModel& own) {
  if (!o.data.empty()) throw Error("hmm align: give --data (a labelled corpus) or --text/--text-file with a WAV, not both");
  if (o.wavs.size() != 1) throw Error("hmm align --text: give exactly one WAV (the recording the script belongs to)");
  const fs::path& wav = o.wavs.front();
  const std::string script = script_text(o.text, o.text_file);
  const std::vector<std::string> phones = script_phones(script, o.text_file, o.language, o.word_pauses, wav);
  const std::vector<float> samples = audio::read_speech(wav);
  const audio::RecordingFeatures speech{audio::compute_features(samples), static_cast<double>(samples.size()) / audio::kSampleRate};
  const std::optional<hmm::PhoneModel> many_voices = hmm::load_many_voices(o.model, own);
  const hmm::PhoneModel& model = hmm::hearing_model(own, many_voices, speech.features);
  pipeline::ScriptAlignment aligned;
  try {
    pipeline::ScriptCheckOptions check;
    check.refuse = !o.trust_script;
    // As animate --text: English scripts are checked word by word too.
    aligned = o.language == "en"
                  ? pipeline::align_script_with_words(model, speech.features, phones, pipeline::script_words(script),
                                                      words::WordRecognizer().recognize(samples), check)
                  : pipeline::align_script(model, speech.features, phones, check);
  } catch (const Error& e) {
    throw Error(wav.string() + ": " + e.what());
  }
  if (!aligned.check.matches)
    std::fprintf(stderr, "hmm align: warning: %s: the script does not match the audio from %.2f s on; aligned to it "
                 "anyway (--trust-script)\n", wav.c_str(), aligned.check.parting_time_s());
  const fs::path lab = o.out / (wav.stem().string() + ".lab");
  hmm::write_htk_lab(lab, path_labels(model, aligned.path, o.level, o.frame_times));
  std::printf("%s (script check: mean gap %.2f, worst window %.2f nats/frame; speaker adaptation: %s)\n", lab.c_str(),
              aligned.check.mean_gap, aligned.check.worst_gap, pipeline::mllr_note(aligned.mllr).c_str());
}

void align(const AlignOptions& o) {
  const hmm::PhoneModel model = hmm::load_phone_model(o.model);
  if (o.text_given || !o.text_file.empty()) return align_script(o, model);
  if (o.data.empty()) throw Error("hmm align: give --data (a labelled corpus) or --text/--text-file with a WAV");
  if (!o.wavs.empty()) throw Error("hmm align: WAV files are aligned with --text or --text-file; a corpus with --data");
  const hmm::UtteranceFiles folder = pipeline::find_speech(o.data, o.list);
  const std::vector<hmm::TrainingUtterance> data = hmm::load_utterances(folder, o.threads);
  Progress progress("hmm align", data.size(), "utterances");
  for (const hmm::TrainingUtterance& u : data) {
    hmm::DecodedPath path;
    try {
      path = hmm::force_align_path(model.hmms, u.features, u.phones);
    } catch (const Error& e) {
      throw Error(u.name + ": " + e.what());
    }
    hmm::write_htk_lab(o.out / (u.name + ".lab"), path_labels(model, path, o.level, o.frame_times));
    progress.advance();
  }
}

// A model's phone-start offsets learnt from a timed corpus, without retraining its HMMs:
// boundaries.json written into the model folder, the other files untouched.
void boundaries(const BoundariesOptions& o) {
  hmm::PhoneModel model = hmm::load_phone_model(o.model);
  const std::vector<hmm::TrainingUtterance> data = hmm::load_utterances(pipeline::find_speech(o.data, o.list), o.threads);
  const std::vector<hmm::BoundaryError> starts = hmm::boundary_errors(model.hmms, data, o.threads);
  if (starts.empty())
    throw Error(o.data.string() + ": no phone starts with times in its " + o.list +
                " list (boundary offsets are learnt from timed labels: .lab with times, or .TextGrid)");
  const hmm::BoundaryOffsets offsets = hmm::fit_boundary_offsets(starts);
  const fs::path out = o.model / hmm::kBoundaryOffsetsFile;
  write_file_atomic(out, offsets.to_json().dump(1) + "\n");
  std::printf("%s (from %s): %s\n", out.c_str(), o.data.c_str(), hmm::report_fit(starts, offsets).summary().c_str());
}

// `hmm recognize --recognizer words`: PocketSphinx's words, a word-level .lab per recording
// (no HMMs of ours involved: what the words path of animate starts from).
// Each line "start end word posterior" (HTK's optional score field holds the posterior).
void recognize_words(const RecognizeOptions& o) {
  const words::WordRecognizer recognizer;
  for (const fs::path& wav : o.wavs) {
    std::string text;
    char line[512];
    for (const words::RecognizedWord& w : recognizer.recognize(audio::read_speech(wav))) {
      std::snprintf(line, sizeof line, "%lld %lld %s %.4f\n", std::llround(w.start_s * 1e7), std::llround(w.end_s * 1e7),
                    w.word.c_str(), w.posterior);
      text += line;
    }
    const fs::path lab = o.out / (wav.stem().string() + ".lab");
    write_file_atomic(lab, text);
    std::printf("%s\n", lab.c_str());
  }
}

void recognize(const RecognizeOptions& o) {
  if (o.recognizer == "words") return recognize_words(o);
  hmm::PhoneModel model = hmm::load_phone_model(o.model);
  std::optional<hmm::PhoneModel> many_voices = hmm::load_many_voices(o.model, model);
  for (hmm::PhoneModel* m : {&model, many_voices ? &*many_voices : nullptr}) {
    if (m && o.lm_scale) m->decode.lm_scale = *o.lm_scale;
    if (m && o.insertion_penalty) m->decode.insertion_penalty = *o.insertion_penalty;
  }
  for (const fs::path& wav : o.wavs) {
    hmm::DecodedPath path;
    const bool adapting = o.adapt != "off";
    const std::vector<float> samples = adapting ? audio::read_speech(wav) : std::vector<float>{};
    const Eigen::MatrixXf features = adapting ? audio::compute_features(samples) : audio::read_features(wav).features;
    const hmm::PhoneModel& hearing = hmm::hearing_model(model, many_voices, features);
    if (many_voices)
      std::fprintf(stderr, "hmm recognize: %s: heard by the %s HMMs\n", wav.c_str(),
                   &hearing == &model ? "model's own" : hmm::kManyVoicesFolder);
    if (adapting) {
      pipeline::SpeakerOptions speaker;
      speaker.adaptation = pipeline::parse_adaptation(o.adapt);
      speaker.mllr.ridge_frames = o.adapt_ridge;
      const pipeline::SpeakerRecognition r = pipeline::recognize_speaker(hearing, samples, speaker);
      std::fprintf(stderr, "hmm recognize: %s: %s\n", wav.c_str(), r.note.c_str());
      path = r.path;
    } else {
      path = hmm::recognize_path(hearing.hmms, hearing.bigram, features, hearing.decode);
    }
    const fs::path lab = o.out / (wav.stem().string() + ".lab");
    hmm::write_htk_lab(lab, path_labels(hearing, path, o.level, o.frame_times));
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
  bound_cmd->callback([b] { boundaries(*b); });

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

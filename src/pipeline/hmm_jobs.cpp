#include "pipeline/hmm_jobs.h"

#include <cmath>
#include <cstdio>
#include <iterator>

#include "audio/audio.h"
#include "audio/features.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "hmm/training_data.h"
#include "pipeline/corpus_speech.h"
#include "pipeline/speaker.h"
#include "words/word_recognizer.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

TrainingSpeech read_training_speech(const std::vector<fs::path>& folders, const std::string& list, int threads,
                                    const std::function<void(const fs::path&, size_t)>& on_folder) {
  TrainingSpeech speech;
  std::optional<std::vector<std::string>> silence_phones;
  for (const fs::path& dir : folders) {
    const hmm::UtteranceFiles folder = find_speech(dir, list);
    if (silence_phones && folder.silence_phones != *silence_phones)
      throw Error(dir.string() + ": its silence phones differ from those of " + folders.front().string() +
                  " (corpus.toml silence_phones); one model needs one silence set");
    silence_phones = folder.silence_phones;
    if (on_folder) on_folder(dir, folder.size());
    std::vector<hmm::TrainingUtterance> part = hmm::load_utterances(folder, threads);
    speech.utterances.insert(speech.utterances.end(), std::make_move_iterator(part.begin()),
                             std::make_move_iterator(part.end()));
  }
  if (silence_phones) speech.pauses = PauseNames::from_silence_phones(*silence_phones);
  return speech;
}

TrainedHmms train_hmms(const TrainingSpeech& speech, const std::vector<fs::path>& folders, hmm::RecipeOptions recipe,
                       int threads) {
  recipe.training.pauses = speech.pauses;
  recipe.training.threads = threads;
  TrainedHmms trained;
  // The script check's limits for this model (animate --text, hmm align --text), from
  // speech the model has not been trained on.
  recipe.on_heldout = [&](const hmm::PhoneModel& tuned, const std::vector<hmm::TrainingUtterance>& heldout) {
    trained.script_check = calibrate_script_check(tuned, heldout, threads);
  };
  trained.model = hmm::train_phone_model(speech.utterances, recipe);
  nlohmann::json sources = nlohmann::json::array();
  for (const fs::path& dir : folders) sources.push_back(fs::absolute(dir).lexically_normal().string());
  trained.model.info["data"] = sources.size() == 1 ? sources[0] : sources;
  if (trained.script_check) trained.model.info["script_check"] = trained.script_check->to_json();
  return trained;
}

std::vector<hmm::TrainingUtterance> speaker_speech(const fs::path& data, const std::string& list,
                                                   const std::vector<fs::path>& wavs, int threads) {
  if (data.empty() == wavs.empty()) throw Error("hmm adapt: give --data DIR (with labels) or WAV files, not both");
  if (!data.empty()) return hmm::load_utterances(find_speech(data, list), threads);
  std::vector<hmm::TrainingUtterance> speech;
  for (const fs::path& wav : wavs) speech.push_back({wav.stem().string(), audio::read_features(wav).features, {}, {}});
  return speech;
}

hmm::AdaptationReport adapt_model_folder(const fs::path& model, const std::vector<hmm::TrainingUtterance>& speech,
                                         const hmm::AdaptationOptions& options, const fs::path& out) {
  hmm::AdaptationReport report;
  const hmm::PhoneModel adapted = adapt_to_speaker(hmm::load_phone_model(model), speech, options, &report);
  if (!report.adapted) throw Error("hmm adapt: not adapted: " + report.reason + " (nothing written)");
  hmm::save_phone_model(out, adapted);
  if (fs::exists(model / "face.json") && !fs::equivalent(model, out))
    fs::copy_file(model / "face.json", out / "face.json", fs::copy_options::overwrite_existing);
  return report;
}

std::vector<hmm::Label> path_labels(const hmm::PhoneModel& model, const hmm::DecodedPath& path, bool states,
                                    bool frame_times) {
  return hmm::path_labels(model.hmms, path, states, frame_times ? hmm::BoundaryOffsets{} : model.boundaries);
}

void align_folder(const hmm::PhoneModel& model, const fs::path& data, const std::string& list, const fs::path& out,
                  bool states, bool frame_times, int threads, const std::function<void(size_t, size_t)>& on_utterance) {
  const std::vector<hmm::TrainingUtterance> speech = hmm::load_utterances(find_speech(data, list), threads);
  for (size_t i = 0; i < speech.size(); ++i) {
    const hmm::TrainingUtterance& u = speech[i];
    hmm::DecodedPath path;
    try {
      path = hmm::force_align_path(model.hmms, u.features, u.phones);
    } catch (const Error& e) {
      throw Error(u.name + ": " + e.what());
    }
    hmm::write_htk_lab(out / (u.name + ".lab"), path_labels(model, path, states, frame_times));
    if (on_utterance) on_utterance(i + 1, speech.size());
  }
}

RecordingAlignment align_recording(const hmm::PhoneModel& own, const std::optional<hmm::PhoneModel>& many_voices,
                                   const fs::path& wav, const ScriptInput& script, const ScriptCheckOptions& check,
                                   const fs::path& out, bool states, bool frame_times) {
  const ScriptTarget target = read_script(script, wav, own.hmms.pauses);
  const std::vector<float> samples = audio::read_speech(wav);
  const Eigen::MatrixXf features = audio::compute_features(samples);
  RecordingAlignment r;
  const hmm::Hearing hearing = hmm::hear(own, many_voices, features);
  const hmm::DecodedPath* heard = hearing.heard ? &*hearing.heard : nullptr;
  r.hmms = hearing.model;
  // As `animate --text` checks (its default adaptation): on the features warped to the speaker.
  const SpeakerRecognition speaker =
      warp_for_script(*r.hmms, samples, features, heard, check.adapt ? parse_adaptation(kDefaultAdaptation) : Adaptation::off);
  const bool warped = speaker.warp != 1.0f;
  const Eigen::MatrixXf& checked = warped ? speaker.features : features;
  if (warped) heard = &speaker.path;
  try {
    r.aligned = target.words.empty() ? align_script(*r.hmms, checked, target.phones, check, heard)
                                     : align_script_with_words(*r.hmms, checked, target.phones, target.words,
                                                               words::WordRecognizer().recognize(samples), check,
                                                               nullptr, heard);
  } catch (const Error& e) {
    throw Error(wav.string() + ": " + e.what());
  }
  r.adaptation = adaptation_note(speaker.note, r.aligned.mllr);
  r.lab = out / (wav.stem().string() + ".lab");
  hmm::write_htk_lab(r.lab, path_labels(*r.hmms, r.aligned.path, states, frame_times));
  return r;
}

LearntBoundaries learn_boundaries(const fs::path& model_dir, const fs::path& data, const std::string& list, int threads) {
  const hmm::PhoneModel model = hmm::load_phone_model(model_dir);
  const std::vector<hmm::TrainingUtterance> speech = hmm::load_utterances(find_speech(data, list), threads);
  const std::vector<hmm::BoundaryError> starts = hmm::boundary_errors(model.hmms, speech, threads);
  if (starts.empty())
    throw Error(data.string() + ": no phone starts with times in its " + list +
                " list (boundary offsets are learnt from timed labels: .lab with times, or .TextGrid)");
  const hmm::BoundaryOffsets offsets = hmm::fit_boundary_offsets(starts);
  LearntBoundaries learnt{model_dir / hmm::kBoundaryOffsetsFile, hmm::report_fit(starts, offsets).summary()};
  write_file_atomic(learnt.file, offsets.to_json().dump(1) + "\n");
  return learnt;
}

std::string word_label_text(const words::WordRecognizer& recognizer, const fs::path& wav) {
  std::string text;
  char line[512];
  for (const words::RecognizedWord& w : recognizer.recognize(audio::read_speech(wav))) {
    std::snprintf(line, sizeof line, "%lld %lld %s %.4f\n", std::llround(w.start_s * 1e7), std::llround(w.end_s * 1e7),
                  w.word.c_str(), w.posterior);
    text += line;
  }
  return text;
}

RecognitionModels load_recognition_models(const fs::path& model, std::optional<double> lm_scale,
                                          std::optional<double> insertion_penalty) {
  RecognitionModels models{hmm::load_phone_model(model), std::nullopt};
  models.many_voices = hmm::load_many_voices(model, models.own);
  for (hmm::PhoneModel* m : {&models.own, models.many_voices ? &*models.many_voices : nullptr}) {
    if (m && lm_scale) m->decode.lm_scale = *lm_scale;
    if (m && insertion_penalty) m->decode.insertion_penalty = *insertion_penalty;
  }
  return models;
}

Recognition recognize_recording(const hmm::PhoneModel& own, const std::optional<hmm::PhoneModel>& many_voices,
                                const fs::path& wav, const std::optional<SpeakerOptions>& speaker) {
  Recognition r;
  // The free recognitions the choice of HMMs was made on are reused, not decoded again.
  if (!speaker || speaker->adaptation == Adaptation::off) {
    const Eigen::MatrixXf features = audio::read_features(wav).features;
    hmm::Hearing hearing = hmm::hear(own, many_voices, features);
    r.hmms = hearing.model;
    r.path = hearing.heard ? std::move(*hearing.heard)
                           : hmm::recognize_path(r.hmms->hmms, r.hmms->bigram, features, r.hmms->decode);
    return r;
  }
  const std::vector<float> samples = audio::read_speech(wav);
  const Eigen::MatrixXf features = audio::compute_features(samples);
  const hmm::Hearing hearing = hmm::hear(own, many_voices, features);
  r.hmms = hearing.model;
  SpeakerRecognition heard =
      recognize_speaker(*r.hmms, samples, *speaker, &features, hearing.heard ? &*hearing.heard : nullptr);
  r.path = std::move(heard.path);
  r.adaptation = std::move(heard.note);
  return r;
}

void recognize_to_labels(const RecognizeJob& job, const std::vector<fs::path>& wavs, const fs::path& out,
                         const std::function<void(const fs::path&, const fs::path&, const std::vector<std::string>&)>& on_written) {
  std::optional<words::WordRecognizer> words;
  if (!job.models) words.emplace();
  for (const fs::path& wav : wavs) {
    const fs::path lab = out / (wav.stem().string() + ".lab");
    std::vector<std::string> notes;
    if (words) {
      write_file_atomic(lab, word_label_text(*words, wav));
    } else {
      const Recognition r = recognize_recording(job.models->own, job.models->many_voices, wav, job.speaker);
      if (job.models->many_voices)
        notes.push_back(std::string("heard by the ") + (r.hmms == &job.models->own ? "model's own" : hmm::kManyVoicesFolder) +
                        " HMMs");
      if (!r.adaptation.empty()) notes.push_back(r.adaptation);
      hmm::write_htk_lab(lab, path_labels(*r.hmms, r.path, job.states, job.frame_times));
    }
    if (on_written) on_written(wav, lab, notes);
  }
}

}  // namespace speechface::pipeline

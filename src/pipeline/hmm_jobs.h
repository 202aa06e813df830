// The `speechface hmm` jobs on folders and recordings: train a phone model on speech
// folders, adapt it to a speaker, align a labelled corpus or one recording to its script,
// learn phone-start offsets, recognise. app/hmm_command.cpp parses options and prints; the
// work, and every rule it follows (which folders make one model, which HMMs hear a voice),
// is here.
#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hmm/labels.h"
#include "hmm/phone_model.h"
#include "pipeline/script.h"
#include "pipeline/speaker.h"
#include "pipeline/speech_input.h"
#include "words/word_recognizer.h"

namespace speechface::pipeline {

// Speech for one model from several folders (find_speech each: corpus folders or the LJ
// Speech layout, `list` of each corpus). Their silence phones must agree (one model, one
// silence set: an Error names the folder that differs). `on_folder(dir, utterances)` is
// told of each folder before it is read.
struct TrainingSpeech {
  std::vector<hmm::TrainingUtterance> utterances;
  PauseNames pauses;  // from the folders' silence_phones
};
TrainingSpeech read_training_speech(const std::vector<std::filesystem::path>& folders, const std::string& list,
                                    int threads = 0,
                                    const std::function<void(const std::filesystem::path&, size_t)>& on_folder = {});

// `hmm train`: the phone model of `speech` by `recipe` (its pauses set from the speech, its
// E-step on `threads`),
// with the script check's limits calibrated on the held-out utterances (info.json
// "script_check") and the source folders recorded (info.json "data").
struct TrainedHmms {
  hmm::PhoneModel model;
  std::optional<ScriptCheckCalibration> script_check;  // none when nothing was held out
};
TrainedHmms train_hmms(const TrainingSpeech& speech, const std::vector<std::filesystem::path>& folders,
                       hmm::RecipeOptions recipe, int threads = 0);

// `hmm adapt`: one speaker's speech, labelled (`data`, a folder as find_speech reads it) or
// not (`wavs`, exactly one of the two given), as adapt_to_speaker takes it.
std::vector<hmm::TrainingUtterance> speaker_speech(const std::filesystem::path& data, const std::string& list,
                                                   const std::vector<std::filesystem::path>& wavs, int threads = 0);

// `hmm adapt`: the model folder `model` adapted to `speech` (adapt_to_speaker) written as the
// model folder `out`; the face model beside the HMMs (face.json) comes along, so an adapted
// speechface model animates as before. Nothing is written when too little speech adapted
// nothing (an Error with the reason).
hmm::AdaptationReport adapt_model_folder(const std::filesystem::path& model, const std::vector<hmm::TrainingUtterance>& speech,
                                         const hmm::AdaptationOptions& options, const std::filesystem::path& out);

// The labels of a path: phone starts moved by the model's learnt offsets unless
// `frame_times`; state-level labels when `states`.
std::vector<hmm::Label> path_labels(const hmm::PhoneModel& model, const hmm::DecodedPath& path, bool states,
                                    bool frame_times);

// `hmm align --data`: every utterance of a labelled folder force-aligned, OUT/NAME.lab each;
// `on_utterance(done, of)` after each one written.
void align_folder(const hmm::PhoneModel& model, const std::filesystem::path& data, const std::string& list,
                  const std::filesystem::path& out, bool states, bool frame_times, int threads = 0,
                  const std::function<void(size_t, size_t)>& on_utterance = {});

// `hmm align --text`: one recording against its script (read_script: its phones by `own`'s
// pause names, and for English its words, checked word by word against PocketSphinx as
// animate --text is), by the HMMs that hear the voice (the model's own or its many voices',
// hmm::hear), written to OUT/NAME.lab (state-level when `states`; phone starts at the frames'
// own boundaries when `frame_times`). Errors name `wav`, or --text / the script file.
struct RecordingAlignment {
  ScriptAlignment aligned;
  const hmm::PhoneModel* hmms = nullptr;  // `own` or `many_voices`'s set that aligned it
  std::filesystem::path lab;              // the label file written
  std::string adaptation;                 // what the speaker adaptation did (adaptation_note)
};
RecordingAlignment align_recording(const hmm::PhoneModel& own, const std::optional<hmm::PhoneModel>& many_voices,
                                   const std::filesystem::path& wav, const ScriptInput& script,
                                   const ScriptCheckOptions& check, const std::filesystem::path& out, bool states,
                                   bool frame_times);

// `hmm boundaries`: the model folder's phone-start offsets learnt from a timed corpus, written
// into MODEL/boundaries.json (HMMs untouched). Returns the file and the fit's summary line.
struct LearntBoundaries {
  std::filesystem::path file;
  std::string summary;
};
LearntBoundaries learn_boundaries(const std::filesystem::path& model, const std::filesystem::path& data,
                                  const std::string& list, int threads = 0);

// `hmm recognize --recognizer words`: PocketSphinx's words of a recording as a word-level
// .lab's text, a line "start end word posterior" each (HTK's score field holds the posterior).
std::string word_label_text(const words::WordRecognizer& recognizer, const std::filesystem::path& wav);

// `hmm recognize`'s HMMs: the model folder's own and, when it has them, its many voices',
// the decoder's LM scale and insertion penalty of both overridden where given.
struct RecognitionModels {
  hmm::PhoneModel own;
  std::optional<hmm::PhoneModel> many_voices;
};
RecognitionModels load_recognition_models(const std::filesystem::path& model, std::optional<double> lm_scale,
                                          std::optional<double> insertion_penalty);

// `hmm recognize`: free phone recognition of one recording by the HMMs that hear it, with
// unsupervised adaptation when `speaker.adaptation` is not off.
struct Recognition {
  hmm::DecodedPath path;
  const hmm::PhoneModel* hmms = nullptr;  // the set that heard it: `own` or *many_voices
  std::string adaptation;                 // what adaptation did, when asked for
};
Recognition recognize_recording(const hmm::PhoneModel& own, const std::optional<hmm::PhoneModel>& many_voices,
                                const std::filesystem::path& wav, const std::optional<SpeakerOptions>& speaker);

// `hmm recognize` of several recordings, each into OUT/NAME.lab: PocketSphinx's words (no
// `models`: word_label_text), or the phone loop of the HMMs that hear it (recognize_recording,
// `speaker`'s adaptation when given; state-level labels when `states`, phone starts at the
// frames' own boundaries when `frame_times`). `on_written(wav, lab, notes)` after each file, the
// notes what the user should hear of it (which HMMs heard it, what adaptation did).
struct RecognizeJob {
  std::optional<RecognitionModels> models;  // none: PocketSphinx's words
  std::optional<SpeakerOptions> speaker;
  bool states = true, frame_times = false;
};
void recognize_to_labels(const RecognizeJob& job, const std::vector<std::filesystem::path>& wavs,
                         const std::filesystem::path& out,
                         const std::function<void(const std::filesystem::path&, const std::filesystem::path&,
                                                  const std::vector<std::string>&)>& on_written);

}  // namespace speechface::pipeline

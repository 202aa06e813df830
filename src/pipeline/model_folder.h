// The model folder (docs/model-format.md): MODEL/face.json beside the phone recogniser's
// files (hmmdefs.mmf, phones.list, bigram.json, info.json). One load and one save for every
// caller, so `face train`, `face eval`, `animate` and scenes read it the same way.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "face/model_file.h"
#include "hmm/phone_model.h"

namespace speechface::pipeline {

struct SpeechFaceModel {
  face::FaceModelFile face;
  hmm::PhoneModel phones;  // the HMMs the face tables were trained through
  // MODEL/many-voices/ when the folder has it (hmm/phone_model.h): the HMMs of many speakers,
  // for the voices `phones` hears worse.
  std::optional<hmm::PhoneModel> many_voices;

  // The HMMs that recognise and align `features` (hmm::hearing_model of the two).
  const hmm::PhoneModel& hearing(const Eigen::MatrixXf& features) const {
    return hmm::hearing_model(phones, many_voices, features);
  }
  // The same choice with the free recognitions it was made on (hmm::hear).
  hmm::Hearing hear(const Eigen::MatrixXf& features) const { return hmm::hear(phones, many_voices, features); }
  bool is_many_voices(const hmm::PhoneModel& m) const { return many_voices && &m == &*many_voices; }
};

// Reads MODEL/face.json, the HMM files beside it and MODEL/many-voices/ when there is one;
// errors name the folder and the file.
SpeechFaceModel load_model(const std::filesystem::path& dir);

// Writes MODEL/face.json and copies the recogniser's files from `hmm_dir` (a folder from
// `hmm train`) byte for byte, each atomically; hidden files (temporaries) are skipped.
// `many_voices_dir` (another `hmm train` folder) is copied the same way into MODEL/many-voices/,
// checked first to have the phones and states of `hmm_dir`'s HMMs; empty: `hmm_dir`'s own
// many-voices/ when it has one (a model folder given as the HMMs), else none (a stale one
// in MODEL would be another model's, and is removed).
void save_model(const std::filesystem::path& dir, const face::FaceModelFile& face, const std::filesystem::path& hmm_dir,
                const std::filesystem::path& many_voices_dir = {});

// `model info`: the folder, face.json summarised (face::summarize) and the folder's entries by
// name (folders with a trailing /), as lines of text. Reads face.json alone, so a folder whose
// HMM files are missing is still described. Throws Error when `dir` is not a folder.
std::string describe_model_folder(const std::filesystem::path& dir);

}  // namespace speechface::pipeline

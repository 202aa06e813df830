// The model folder (docs/model-format.md): MODEL/face.json beside the phone recogniser's
// files (hmmdefs.mmf, phones.list, bigram.json, info.json). One load and one save for every
// caller, so `face train`, `face eval`, `animate` and scenes read it the same way.
#pragma once
#include <filesystem>

#include "face/model_file.h"
#include "hmm/phone_model.h"

namespace speechface::pipeline {

struct SpeechFaceModel {
  face::FaceModelFile face;
  hmm::PhoneModel phones;
};

// Reads MODEL/face.json and the HMM files beside it; errors name the folder and the file.
SpeechFaceModel load_model(const std::filesystem::path& dir);

// Writes MODEL/face.json and copies the recogniser's files from `hmm_dir` (a folder from
// `hmm train`) byte for byte, each atomically; hidden files (temporaries) are skipped.
void save_model(const std::filesystem::path& dir, const face::FaceModelFile& face, const std::filesystem::path& hmm_dir);

}  // namespace speechface::pipeline

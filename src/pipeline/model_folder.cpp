#include "pipeline/model_folder.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

SpeechFaceModel load_model(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a folder (expected a model folder from `face train`)");
  SpeechFaceModel model;
  model.face = face::read_face_model(dir);
  model.phones = hmm::load_phone_model(dir);
  model.many_voices = hmm::load_many_voices(dir, model.phones);
  return model;
}

void save_model(const fs::path& dir, const face::FaceModelFile& face, const fs::path& hmm_dir) {
  face::write_face_model(dir, face);
  for (const fs::directory_entry& entry : fs::directory_iterator(hmm_dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == face::kFaceFileName) continue;
    if (entry.path().filename().string().front() == '.') continue;  // temporaries of atomic writes
    write_file_atomic(dir / entry.path().filename(), read_file(entry.path()));
  }
  // Offsets of an earlier model in this folder would move this one's labels.
  if (!fs::exists(hmm_dir / hmm::kBoundaryOffsetsFile)) fs::remove(dir / hmm::kBoundaryOffsetsFile);
}

}  // namespace speechface::pipeline

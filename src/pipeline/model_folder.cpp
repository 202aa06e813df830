#include "pipeline/model_folder.h"

#include <algorithm>
#include <vector>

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

namespace {
// Every regular, non-hidden file of `from` (hidden: temporaries of atomic writes) into `to`,
// each atomically; face.json is the caller's.
void copy_hmm_files(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const fs::directory_entry& entry : fs::directory_iterator(from)) {
    if (!entry.is_regular_file() || entry.path().filename() == face::kFaceFileName) continue;
    if (entry.path().filename().string().front() == '.') continue;
    write_file_atomic(to / entry.path().filename(), read_file(entry.path()));
  }
  // Offsets of an earlier model in this folder would move this one's labels.
  if (!fs::exists(from / hmm::kBoundaryOffsetsFile)) fs::remove(to / hmm::kBoundaryOffsetsFile);
}
}  // namespace

void save_model(const fs::path& dir, const face::FaceModelFile& face, const fs::path& hmm_dir,
                const fs::path& many_voices_dir) {
  // A model folder given as the HMMs brings its many voices along, as it brings its files.
  fs::path many = many_voices_dir;
  if (many.empty() && fs::is_directory(hmm_dir / hmm::kManyVoicesFolder)) many = hmm_dir / hmm::kManyVoicesFolder;
  if (!many.empty())  // refused before anything is written
    hmm::check_same_states(hmm::load_phone_model(hmm_dir), hmm::load_phone_model(many), many);
  face::write_face_model(dir, face);
  copy_hmm_files(hmm_dir, dir);
  const fs::path target = dir / hmm::kManyVoicesFolder;
  if (!many.empty() && fs::exists(target) && fs::equivalent(many, target)) return;  // already in place
  fs::remove_all(target);  // another model's many voices must not stay beside these HMMs
  if (!many.empty()) copy_hmm_files(many, target);
}

std::string describe_model_folder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a folder (expected a model folder)");
  std::string text = "model           " + dir.string() + "\n" + face::summarize(face::read_face_model(dir));
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string() + (entry.is_directory() ? "/" : ""));
  std::sort(names.begin(), names.end());  // the same lines on every file system
  text += "files          ";
  for (const std::string& name : names) text += " " + name;
  return text + "\n";
}

}  // namespace speechface::pipeline

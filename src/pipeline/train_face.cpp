#include "pipeline/train_face.h"

#include <mutex>

#include "core/error.h"
#include "core/parallel.h"
#include "pipeline/alignment.h"
#include "pipeline/corpus_speech.h"

namespace speechface::pipeline {

TrainFaceOptions default_train_face_options() {
  TrainFaceOptions o;
  o.face.pca.components = 5;
  o.face.selection = face::SelectionOptions{};
  o.face.closure = face::ClosureSelection{};
  return o;
}

std::vector<face::AlignedFaceUtterance> align_training_faces(const corpus::Corpus& corpus, const hmm::PhoneModel& phones,
                                                             int threads,
                                                             const std::function<void(std::size_t, std::size_t)>& progress) {
  if (corpus.base_face != "leading-silence")
    throw Error((corpus.root / "corpus.toml").string() + ": base_face '" + corpus.base_face +
                "' is not supported by face train (expected \"leading-silence\")");
  const std::vector<hmm::TrainingUtterance> data = load_speech(corpus, corpus.train, threads);
  std::vector<face::AlignedFaceUtterance> utterances(data.size());
  std::mutex mutex;
  std::size_t done = 0;
  parallel_for(data.size(), threads, [&](std::size_t i) {
    const hmm::TrainingUtterance& u = data[i];
    StatePath path = force_align(phones, u);
    Eigen::MatrixXd markers = face_markers_on_feature_frames(corpus, u.name, u.features.rows());
    if (!markers.allFinite())
      throw Error(corpus.markers(u.name).string() + ": gaps longer than 0.1 s remain after filling; " +
                  "the face model needs complete training markers (fill them or leave " + u.name + " out of train.list)");
    utterances[i] = {u.name, std::move(path.phone), std::move(path.state), std::move(markers)};
    const std::lock_guard<std::mutex> lock(mutex);
    if (progress) progress(++done, data.size());
  });
  return utterances;
}

face::FaceModelFile train_face(const corpus::Corpus& corpus, const hmm::PhoneModel& phones, TrainFaceOptions options) {
  const std::vector<face::AlignedFaceUtterance> utterances =
      align_training_faces(corpus, phones, options.threads, options.progress);
  options.face.mapping.silence_phones = corpus.silence_phones;
  options.face.marker_names = corpus.face_markers;
  if (options.face.selection && options.face.selection->folds < 2) options.face.selection.reset();
  if (options.face.selection) options.face.selection->threads = options.threads;
  // The lip closure's taper is cross-validated over the same folds; without folds, none.
  if (options.face.closure) {
    if (!options.face.selection) options.face.closure.reset();
    else options.face.closure->folds = options.face.selection->folds, options.face.closure->threads = options.threads;
  }
  return face::train_face_model(utterances, options.face);
}

}  // namespace speechface::pipeline

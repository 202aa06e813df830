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
  return o;
}

face::FaceModelFile train_face(const corpus::Corpus& corpus, const hmm::PhoneModel& phones, TrainFaceOptions options) {
  if (corpus.base_face != "leading-silence")
    throw Error((corpus.root / "corpus.toml").string() + ": base_face '" + corpus.base_face +
                "' is not supported by face train (expected \"leading-silence\")");
  const std::vector<hmm::TrainingUtterance> data = load_speech(corpus, corpus.train, options.threads);
  std::vector<face::AlignedFaceUtterance> utterances(data.size());
  std::mutex mutex;
  std::size_t done = 0;
  parallel_for(data.size(), options.threads, [&](std::size_t i) {
    const hmm::TrainingUtterance& u = data[i];
    StatePath path = force_align(phones, u);
    Eigen::MatrixXd markers = face_markers_on_feature_frames(corpus, u.name, u.features.rows());
    if (!markers.allFinite())
      throw Error(corpus.markers(u.name).string() + ": gaps longer than 0.1 s remain after filling; " +
                  "the face model needs complete training markers (fill them or leave " + u.name + " out of train.list)");
    utterances[i] = {u.name, std::move(path.phone), std::move(path.state), std::move(markers)};
    const std::lock_guard<std::mutex> lock(mutex);
    if (options.progress) options.progress(++done, data.size());
  });
  options.face.mapping.silence_phones = corpus.silence_phones;
  options.face.marker_names = corpus.face_markers;
  if (options.face.selection && options.face.selection->folds < 2) options.face.selection.reset();
  if (options.face.selection) options.face.selection->threads = options.threads;
  return face::train_face_model(utterances, options.face);
}

}  // namespace speechface::pipeline

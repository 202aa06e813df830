// What `face train`, `face eval` and `animate` share: the model folder (face.json + the
// phone recogniser beside it, docs/model-format.md), state paths as per-frame phone names,
// and a corpus utterance's face markers on the 100 Hz feature frames.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "corpus/corpus.h"
#include "face/model_file.h"
#include "hmm/decode.h"
#include "hmm/phone_model.h"

namespace speechface::app {

struct SpeechFaceModel {
  face::FaceModelFile face;
  hmm::PhoneModel phones;
};
// Reads MODEL/face.json and the HMM files beside it; errors name the folder and the file.
SpeechFaceModel load_speechface_model(const std::filesystem::path& dir);

// Per 100 Hz frame: the phone (model name) and its 0-based emitting state.
struct StatePath {
  std::vector<std::string> phone;
  std::vector<int> state;
};
StatePath to_state_path(const hmm::HmmSet& set, const std::vector<hmm::FrameState>& frames);

// The corpus utterance's head-stabilised FACE markers (corpus.toml's face_markers, in that
// order; head markers left out) as frames x 3N mm, resampled without aliasing so that row t
// lies at the centre of feature frame t (audio::frame_time) and there are exactly
// `feature_frames` rows (docs/face-model.md). Gaps stay NaN.
Eigen::MatrixXd face_markers_on_feature_frames(const corpus::Corpus& corpus, const std::string& utt,
                                               long feature_frames);

// `speechface animate`: speech in `wav` -> an ANIM file at `fps` (what audio-driven
// scenes run before they render).
void animate_speech(const std::filesystem::path& wav, const std::filesystem::path& model, const std::string& method,
                    double fps, const std::filesystem::path& out, const std::string& format = "");

using speechface::parallel_for;  // core/parallel.h

}  // namespace speechface::app

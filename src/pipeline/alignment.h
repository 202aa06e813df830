// Where the HMMs meet the face: a decoded or forced state path as per-frame phone names,
// and a corpus utterance's face markers brought onto the same 100 Hz feature frames.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "corpus/corpus.h"
#include "hmm/adaptation.h"
#include "hmm/decode.h"
#include "hmm/phone_model.h"
#include "hmm/train.h"

namespace speechface::pipeline {

// Per 100 Hz frame: the phone (model name) and its 0-based emitting state.
struct StatePath {
  std::vector<std::string> phone;
  std::vector<int> state;
};
StatePath to_state_path(const hmm::HmmSet& set, const std::vector<hmm::FrameState>& frames);

// The states the face tables are read with, for a recording the HMMs `hearing`
// (SpeechFaceModel::hearing) recognised or aligned as `heard`. The tables were trained
// through the model's own HMMs (`own`), and the state boundaries of two HMM sets sit
// differently even where their phones agree (the silence's states mean different things, a
// phone's middle state starts a frame or two apart), so the many voices' HMMs decide *what*
// is said and the own HMMs *when*: `phones` (a script's or the words' phones with their
// optional pauses; empty: `heard`'s phones, pauses included) are force-aligned with the own
// HMMs, their means first adapted to the recording when `adapt` (unsupervised, along the own
// HMMs' free recognition, as the script check adapts; `own_recognised`: that recognition when
// the caller has it, hmm::Hearing::own). With `hearing` the own HMMs: `heard`.
StatePath table_state_path(const hmm::PhoneModel& own, const hmm::PhoneModel& hearing, const Eigen::MatrixXf& features,
                           const hmm::DecodedPath& heard, std::vector<std::string> phones, bool adapt,
                           const hmm::AdaptationOptions& mllr = {}, const hmm::DecodedPath* own_recognised = nullptr);

// Forced alignment of one utterance to its labelled phones; the error names the utterance.
StatePath force_align(const hmm::PhoneModel& phones, const hmm::TrainingUtterance& utterance);

// The corpus utterance's head-stabilised FACE markers (corpus.toml's face_markers, in that
// order; head markers left out) as frames x 3N mm, resampled without aliasing so that row t
// lies at the centre of feature frame t (audio::frame_time) and there are exactly
// `feature_frames` rows (docs/face-model.md). Gaps stay NaN.
Eigen::MatrixXd face_markers_on_feature_frames(const corpus::Corpus& corpus, const std::string& utt,
                                               long feature_frames);

}  // namespace speechface::pipeline

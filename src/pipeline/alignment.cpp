#include "pipeline/alignment.h"

#include "audio/audio.h"
#include "audio/features.h"
#include "core/error.h"
#include "face/resample.h"

namespace speechface::pipeline {

StatePath to_state_path(const hmm::HmmSet& set, const std::vector<hmm::FrameState>& frames) {
  StatePath path;
  path.phone.reserve(frames.size());
  path.state.reserve(frames.size());
  for (const hmm::FrameState& f : frames) {
    path.phone.push_back(set.model_name(f.model));
    path.state.push_back(f.state);
  }
  return path;
}

StatePath table_state_path(const hmm::PhoneModel& own, const hmm::PhoneModel& hearing, const Eigen::MatrixXf& features,
                           const hmm::DecodedPath& heard, std::vector<std::string> phones, bool adapt,
                           const hmm::AdaptationOptions& mllr, const hmm::DecodedPath* own_recognised) {
  if (&own == &hearing) return to_state_path(own.hmms, heard.frames);
  if (phones.empty())
    for (const hmm::PhoneSegment& p : heard.phones) phones.push_back(hearing.hmms.model_name(p.model));
  if (own.hmms.short_pause_model() < 0) std::erase(phones, own.hmms.pauses.short_pause);
  try {
    hmm::HmmSet adapted;
    hmm::AdaptationReport report;
    if (adapt) {
      // Along free recognition, not the phones' alignment: on 21 asterisk prompts the face of
      // the words came 0.371 mm from the script's this way and 0.426 mm with supervised MLLR
      // (docs/benchmarks.md); the script check adapts the same way.
      const std::vector<hmm::FrameState> along =
          own_recognised ? own_recognised->frames : hmm::recognize(own.hmms, own.bigram, features, own.decode);
      adapted = hmm::adapt_means(own.hmms, {&features}, {along}, mllr, &report);
    }
    return to_state_path(own.hmms, hmm::force_align(report.adapted ? adapted : own.hmms, features, phones));
  } catch (const Error&) {
    // Both sets have the same phones and states, so a path the hearing HMMs found has room
    // for the own ones; should it not, their states by phone and number are the next best.
    return to_state_path(hearing.hmms, heard.frames);
  }
}

StatePath force_align(const hmm::PhoneModel& phones, const hmm::TrainingUtterance& u) {
  try {
    return to_state_path(phones.hmms, hmm::force_align(phones.hmms, u.features, u.phones));
  } catch (const Error& e) {
    throw Error(u.name + ": " + e.what());
  }
}

Eigen::MatrixXd face_markers_on_feature_frames(const corpus::Corpus& corpus, const std::string& utt,
                                               long feature_frames) {
  const markers::MarkerData data = corpus::load_stabilised_markers(corpus, utt);
  if (data.rate <= 0) throw Error(corpus.markers(utt).string() + ": marker rate is not positive");
  const auto n = static_cast<Eigen::Index>(corpus.face_markers.size());
  Eigen::MatrixXd frames(data.frames, 3 * n);
  for (Eigen::Index m = 0; m < n; ++m) {
    const int index = data.marker_index(corpus.face_markers[static_cast<std::size_t>(m)]);
    if (index < 0)
      throw Error(corpus.markers(utt).string() + ": face marker '" + corpus.face_markers[static_cast<std::size_t>(m)] +
                  "' is missing");
    for (int f = 0; f < data.frames; ++f) frames.block<1, 3>(f, 3 * m) = data.at(f, index).transpose();
  }
  // Marker frame 0 is at 0 s; feature frame t is centred at frame_time(t).
  face::ResampleOptions options;
  options.output_start_s = audio::frame_time(0);
  options.output_frames = feature_frames;
  constexpr double kFeatureRate = static_cast<double>(audio::kSampleRate) / audio::kFrameShift;  // 100 Hz
  return face::resample(frames, data.rate, kFeatureRate, options);
}

}  // namespace speechface::pipeline

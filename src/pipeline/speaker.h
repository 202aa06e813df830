// Recognition that adapts to the speaker (unsupervised: the content is unknown).
//   vtln: vocal tract length normalisation. Recognise, then pick the filterbank warp whose
//         features give the recognised phones the highest forced-alignment likelihood
//         (HTK's VTLN search over a grid of factors), and recognise the warped features.
//   mllr: recognise, adapt the means to that path by MLLR (hmm/adaptation.h), recognise again.
//   on:   both, VTLN first.
// Too little speech for either leaves the unadapted result, with the reason in the report.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hmm/adaptation.h"
#include "hmm/phone_model.h"
#include "hmm/train.h"

namespace speechface::pipeline {

enum class Adaptation { off, vtln, mllr, on };
// What `animate` and audio-driven scenes use unless told otherwise; why: docs/benchmarks.md.
inline constexpr const char* kDefaultAdaptation = "on";
Adaptation parse_adaptation(const std::string& name);  // "off" | "vtln" | "mllr" | "on"
std::vector<std::string> adaptation_names();

struct SpeakerOptions {
  Adaptation adaptation = Adaptation::off;
  // VTLN searches coarse then fine: the coarse grid, then +-fine_step around its best.
  std::vector<float> warps{0.88f, 0.94f, 1.0f, 1.06f, 1.12f};
  float fine_step = 0.02f;
  // The warp is chosen on at most this much of the recording (a speaker's warp does not
  // change within it), so its cost does not grow with the recording's length.
  double vtln_seconds = 6.0;
  hmm::AdaptationOptions mllr;
};

struct SpeakerRecognition {
  hmm::DecodedPath path;
  Eigen::MatrixXf features;  // what the path was decoded from (warped when VTLN chose so)
  float warp = 1.0f;
  hmm::AdaptationReport mllr;
  // The MLLR-adapted HMMs the path was decoded with; empty: the model's own.
  std::optional<hmm::HmmSet> adapted;
  std::string note;          // one line for the user: what was adapted, or why not
};

// "MLLR on N frames" or "no MLLR (why)": the user's line about one adaptation.
std::string mllr_note(const hmm::AdaptationReport& report);
// The user's line about both adaptations: `vtln_note` (SpeakerRecognition::note of a VTLN
// search; empty when none ran), then MLLR's.
std::string adaptation_note(const std::string& vtln_note, const hmm::AdaptationReport& mllr);

// `samples`: 16 kHz mono speech. `features` (audio::compute_features of the samples) and
// `recognised` (`model`'s unadapted free recognition of them, hmm::Hearing) when the caller
// has them: not computed or decoded again.
SpeakerRecognition recognize_speaker(const hmm::PhoneModel& model, std::span<const float> samples,
                                     const SpeakerOptions& options, const Eigen::MatrixXf* features = nullptr,
                                     const hmm::DecodedPath* recognised = nullptr);

// VTLN alone, for checking and aligning a script (pipeline/script.h; `animate --text`, `hmm
// align --text`): when `adaptation` includes it and there are samples, the features warped to the
// speaker with their free recognition (recognize_speaker's search: the warp is chosen on free
// recognition's phones, never the script's, so that a wrong script is not fitted by it); else
// warp 1 and nothing else set. A voice far from the training voices (espeak-ng's en+f3: warp
// 0.90) otherwise scores its right script like a wrong one (docs/benchmarks.md, "VTLN in the
// script check").
SpeakerRecognition warp_for_script(const hmm::PhoneModel& model, std::span<const float> samples,
                                   const Eigen::MatrixXf& features, const hmm::DecodedPath* recognised,
                                   Adaptation adaptation);

}  // namespace speechface::pipeline

namespace speechface::pipeline {

// One speaker's recordings -> the model's means adapted to them by MLLR (pooled over all
// recordings: more data than one clip, so a stronger transform). Supervised when every
// utterance has phones (forced alignment), else unsupervised (recognition). Returns the
// model unchanged, with the reason in the report, when there is too little speech.
hmm::PhoneModel adapt_to_speaker(const hmm::PhoneModel& model, const std::vector<hmm::TrainingUtterance>& speech,
                                 const hmm::AdaptationOptions& options, hmm::AdaptationReport* report = nullptr);

}  // namespace speechface::pipeline

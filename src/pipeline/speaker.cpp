#include "pipeline/speaker.h"

#include <cstdio>

#include "audio/features.h"
#include "core/error.h"
#include "hmm/decode.h"

namespace speechface::pipeline {

namespace {
struct AdaptationName {
  Adaptation value;
  const char* name;
};
constexpr AdaptationName kNames[] = {
    {Adaptation::off, "off"}, {Adaptation::vtln, "vtln"}, {Adaptation::mllr, "mllr"}, {Adaptation::on, "on"}};

// VTLN needs this much speech (frames outside silence) for its likelihoods to mean anything.
constexpr long kMinVtlnSpeechFrames = 100;

long speech_frames(const hmm::HmmSet& set, const hmm::DecodedPath& path) {
  long n = 0;
  for (const hmm::FrameState& f : path.frames)
    n += set.is_pause(f.model) ? 0 : 1;
  return n;
}
}  // namespace

Adaptation parse_adaptation(const std::string& name) {
  for (const AdaptationName& a : kNames)
    if (name == a.name) return a.value;
  throw Error("unknown adaptation '" + name + "' (expected off, vtln, mllr or on)");
}

std::vector<std::string> adaptation_names() {
  std::vector<std::string> out;
  for (const AdaptationName& a : kNames) out.emplace_back(a.name);
  return out;
}

namespace {

// The model names of a decoded path's phones, in order.
std::vector<std::string> phone_names(const hmm::HmmSet& set, const hmm::DecodedPath& path) {
  std::vector<std::string> out;
  out.reserve(path.phones.size());
  for (const hmm::PhoneSegment& p : path.phones) out.push_back(set.model_name(p.model));
  return out;
}

// HTK's VTLN search: the warp whose features give the recognised phones of the first
// `options.vtln_seconds` the highest forced-alignment likelihood; coarse grid, then
// +-fine_step around its best. 1 when no warp's features can carry the phones; `unusable`
// counts the warps left out so (their features too short for the phones), for the note.
float choose_warp(const hmm::HmmSet& set, std::span<const float> samples, const hmm::DecodedPath& path,
                  const std::vector<std::string>& phones, const SpeakerOptions& options, int& unusable) {
  const int limit = static_cast<int>(options.vtln_seconds * 100);
  std::size_t count = 0;
  int end_frame = 0;
  while (count < path.phones.size() && (count == 0 || path.phones[count].end <= limit))
    end_frame = path.phones[count++].end;
  const std::vector<std::string> prefix_phones(phones.begin(), phones.begin() + static_cast<std::ptrdiff_t>(count));
  const std::span<const float> prefix =
      samples.first(std::min(samples.size(), static_cast<std::size_t>(end_frame) * audio::kFrameShift));
  float best = 1.0f;
  double best_aligned = -1e300;
  auto score = [&](float warp) {
    audio::FeatureOptions f;
    f.warp = warp;
    try {
      const double ll = hmm::force_align_path(set, audio::compute_features(prefix, f), prefix_phones).log_likelihood;
      if (ll > best_aligned) best_aligned = ll, best = warp;
    } catch (const Error&) {
      ++unusable;  // this warp's features cannot carry the phones (too short): not a candidate
    }
  };
  for (const float warp : options.warps) score(warp);
  const float coarse = best;
  for (const float warp : {coarse - options.fine_step, coarse + options.fine_step})
    if (warp >= 0.7f && warp <= 1.4f) score(warp);
  return best;
}

}  // namespace

std::string mllr_note(const hmm::AdaptationReport& report) {
  if (report.adapted) return "MLLR on " + std::to_string(report.frames) + " frames";
  return report.reason.empty() ? "off" : "no MLLR (" + report.reason + ")";
}

std::string adaptation_note(const std::string& vtln_note, const hmm::AdaptationReport& mllr) {
  return vtln_note.empty() ? mllr_note(mllr) : vtln_note + ", " + mllr_note(mllr);
}

SpeakerRecognition recognize_speaker(const hmm::PhoneModel& model, std::span<const float> samples,
                                     const SpeakerOptions& options, const Eigen::MatrixXf* features,
                                     const hmm::DecodedPath* recognised) {
  const hmm::HmmSet& set = model.hmms;
  SpeakerRecognition out;
  out.features = features ? *features : audio::compute_features(samples);
  out.path = recognised ? *recognised : hmm::recognize_path(set, model.bigram, out.features, model.decode);
  const bool vtln = options.adaptation == Adaptation::vtln || options.adaptation == Adaptation::on;
  const bool mllr = options.adaptation == Adaptation::mllr || options.adaptation == Adaptation::on;
  if (vtln) {
    const long speech = speech_frames(set, out.path);
    const std::vector<std::string> phones = phone_names(set, out.path);
    if (speech < kMinVtlnSpeechFrames || phones.empty()) {
      out.note = "no VTLN (" + std::to_string(speech) + " speech frames, fewer than " +
                 std::to_string(kMinVtlnSpeechFrames) + ")";
    } else {
      int unusable = 0;
      out.warp = choose_warp(set, samples, out.path, phones, options, unusable);
      bool recognised_again = false;
      if (out.warp != 1.0f) {
        audio::FeatureOptions f;
        f.warp = out.warp;
        out.features = audio::compute_features(samples, f);
        // With MLLR to follow, the recognised phones re-aligned to the warped features are
        // enough to estimate it from (one recognition saved); without, recognise again.
        bool aligned = false;
        if (mllr) {
          try {
            out.path = hmm::force_align_path(set, out.features, phones);
            aligned = true;
          } catch (const Error&) {
            recognised_again = true;  // the phones do not fit the warped frames: recognise them instead
          }
        }
        if (!aligned) out.path = hmm::recognize_path(set, model.bigram, out.features, model.decode);
      }
      char note[64];
      std::snprintf(note, sizeof note, "VTLN warp %.2f", out.warp);
      out.note = note;
      // The search's fallbacks are said, not taken in silence (issue 33).
      if (unusable > 0) out.note += " (" + std::to_string(unusable) + " warps too short for the phones left out)";
      if (recognised_again) out.note += " (recognised again: the phones did not align to the warped features)";
    }
  }
  if (mllr) {
    hmm::AdaptationReport report;
    for (int pass = 0; pass < options.mllr.passes; ++pass) {
      hmm::AdaptationReport step;
      hmm::HmmSet adapted = hmm::adapt_means(set, {&out.features}, {out.path.frames}, options.mllr, &step);
      if (pass == 0) report = step;
      if (!step.adapted) break;
      report.log_likelihood_after = step.log_likelihood_after;
      out.path = hmm::recognize_path(adapted, model.bigram, out.features, model.decode);
      out.adapted = std::move(adapted);
    }
    out.mllr = report;
    out.note = adaptation_note(out.note, report);
  }
  return out;
}

SpeakerRecognition warp_for_script(const hmm::PhoneModel& model, std::span<const float> samples,
                                   const Eigen::MatrixXf& features, const hmm::DecodedPath* recognised,
                                   Adaptation adaptation) {
  if ((adaptation != Adaptation::vtln && adaptation != Adaptation::on) || samples.empty()) return {};
  SpeakerOptions vtln;
  vtln.adaptation = Adaptation::vtln;
  return recognize_speaker(model, samples, vtln, &features, recognised);
}

hmm::PhoneModel adapt_to_speaker(const hmm::PhoneModel& model, const std::vector<hmm::TrainingUtterance>& speech,
                                 const hmm::AdaptationOptions& options, hmm::AdaptationReport* report) {
  std::vector<const Eigen::MatrixXf*> features;
  std::vector<std::vector<hmm::FrameState>> paths;
  for (const hmm::TrainingUtterance& u : speech) {
    try {
      paths.push_back(u.phones.empty()
                          ? hmm::recognize(model.hmms, model.bigram, u.features, model.decode)
                          : hmm::force_align(model.hmms, u.features, u.phones));
    } catch (const Error& e) {
      throw Error(u.name + ": " + e.what());
    }
    features.push_back(&u.features);
  }
  hmm::PhoneModel out = model;
  out.hmms = hmm::adapt_means(model.hmms, features, paths, options, report);
  return out;
}

}  // namespace speechface::pipeline

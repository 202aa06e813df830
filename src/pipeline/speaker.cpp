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
    n += f.model != set.silence_model() && f.model != set.short_pause_model() ? 1 : 0;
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

SpeakerRecognition recognize_speaker(const hmm::PhoneModel& model, std::span<const float> samples,
                                     const SpeakerOptions& options) {
  const hmm::HmmSet& set = model.hmms;
  SpeakerRecognition out;
  out.features = audio::compute_features(samples);
  out.path = hmm::recognize_path(set, model.bigram, out.features, model.decode);
  const bool vtln = options.adaptation == Adaptation::vtln || options.adaptation == Adaptation::on;
  const bool mllr = options.adaptation == Adaptation::mllr || options.adaptation == Adaptation::on;
  if (vtln) {
    const long speech = speech_frames(set, out.path);
    // The phones of the first vtln_seconds, and the samples they cover.
    const int limit = static_cast<int>(options.vtln_seconds * 100);
    std::vector<std::string> phones;
    int end_frame = 0;
    for (const hmm::PhoneSegment& p : out.path.phones) {
      if (p.end > limit && !phones.empty()) break;
      phones.push_back(set.model_name(p.model));
      end_frame = p.end;
    }
    const std::size_t prefix = std::min(samples.size(), static_cast<std::size_t>(end_frame) * audio::kFrameShift);
    if (speech < kMinVtlnSpeechFrames || phones.empty()) {
      out.note = "no VTLN (" + std::to_string(speech) + " speech frames, fewer than " +
                 std::to_string(kMinVtlnSpeechFrames) + ")";
    } else {
      double best_aligned = -1e300;
      auto score = [&](float warp) {
        audio::FeatureOptions f;
        f.warp = warp;
        try {
          const double ll = hmm::force_align_path(set, audio::compute_features(samples.first(prefix), f), phones).log_likelihood;
          if (ll > best_aligned) {
            best_aligned = ll;
            out.warp = warp;
          }
        } catch (const Error&) {
          // This warp's features cannot carry the phones (too short): not a candidate.
        }
      };
      for (const float warp : options.warps) score(warp);
      const float coarse = out.warp;
      for (const float warp : {coarse - options.fine_step, coarse + options.fine_step})
        if (warp >= 0.7f && warp <= 1.4f) score(warp);
      if (out.warp != 1.0f) {
        audio::FeatureOptions f;
        f.warp = out.warp;
        out.features = audio::compute_features(samples, f);
        // With MLLR to follow, the recognised phones re-aligned to the warped features are
        // enough to estimate it from (one recognition saved); without, recognise again.
        const std::vector<std::string> all = [&] {
          std::vector<std::string> p;
          for (const hmm::PhoneSegment& s : out.path.phones) p.push_back(set.model_name(s.model));
          return p;
        }();
        hmm::DecodedPath realigned;
        bool aligned = false;
        if (mllr) {
          try {
            realigned = hmm::force_align_path(set, out.features, all);
            aligned = true;
          } catch (const Error&) {
          }
        }
        out.path = aligned ? std::move(realigned) : hmm::recognize_path(set, model.bigram, out.features, model.decode);
      }
      char note[64];
      std::snprintf(note, sizeof note, "VTLN warp %.2f", out.warp);
      out.note = note;
    }
  }
  if (mllr) {
    hmm::HmmSet adapted;
    hmm::AdaptationReport report;
    hmm::DecodedPath path = out.path;
    for (int pass = 0; pass < options.mllr.passes; ++pass) {
      hmm::AdaptationReport step;
      hmm::HmmSet next = hmm::adapt_means(set, {&out.features}, {path.frames}, options.mllr, &step);
      if (!step.adapted) {
        if (pass == 0) report = step;
        break;
      }
      if (pass == 0) report = step;
      report.log_likelihood_after = step.log_likelihood_after;
      path = hmm::recognize_path(next, model.bigram, out.features, model.decode);
    }
    out.mllr = report;
    out.path = std::move(path);
    const std::string m = report.adapted ? "MLLR on " + std::to_string(report.frames) + " frames"
                                         : "no MLLR (" + report.reason + ")";
    out.note = out.note.empty() ? m : out.note + ", " + m;
  }
  return out;
}

}  // namespace speechface::pipeline

namespace speechface::pipeline {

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

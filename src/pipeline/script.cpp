#include "pipeline/script.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "audio/features.h"
#include "core/error.h"
#include "core/parallel.h"
#include "corpus/espeak_speech.h"
#include "corpus/generate_phones.h"
#include "hmm/decode.h"
#include "hmm/gmm.h"

namespace speechface::pipeline {

std::vector<std::string> phones_of_text(const std::string& text, const std::string& language, bool word_pauses) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw Error("the script is empty");
  const corpus::Language lang = corpus::parse_language(language);
  corpus::EspeakVoice voice;
  voice.name = corpus::espeak_voice_name(lang);
  const std::string unpronounceable = "the script \"" + text + "\" has nothing espeak-ng can pronounce";
  std::vector<std::string> phones{"sil"};
  try {
    const corpus::EspeakUtterance speech = corpus::synthesize_with_espeak(text, voice);
    for (const corpus::TimedPhone& p : corpus::phones_from_espeak(lang, speech.phonemes, text)) {
      if (word_pauses && p.word_start && phones.back() != "sil" && phones.back() != "sp") phones.emplace_back("sp");
      phones.push_back(p.phone);
    }
  } catch (const Error& e) {
    if (std::string(e.what()).find("no phonemes") != std::string::npos) throw Error(unpronounceable);
    throw;
  }
  const bool any = std::any_of(phones.begin(), phones.end(), [](const std::string& p) { return p != "sil" && p != "sp"; });
  if (!any) throw Error(unpronounceable);
  phones.emplace_back("sil");
  return phones;
}

ScriptCheck check_script(const hmm::HmmSet& set, const Eigen::MatrixXf& features,
                         const std::vector<hmm::FrameState>& aligned, const std::vector<hmm::FrameState>& recognised,
                         const ScriptCheckOptions& options) {
  const std::size_t n = std::min({aligned.size(), recognised.size(), static_cast<std::size_t>(features.rows())});
  ScriptCheck out;
  if (n == 0) return out;
  const hmm::GmmScorer scorer(set.pool_gmms());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = features;
  auto score = [&](const hmm::FrameState& f, std::size_t t) {
    return scorer.log_likelihood(set.model(f.model).states.at(static_cast<std::size_t>(f.state)), x.row(static_cast<Eigen::Index>(t)).data());
  };
  std::vector<double> gap(n);
  double total = 0;
  for (std::size_t t = 0; t < n; ++t) {
    gap[t] = score(recognised[t], t) - score(aligned[t], t);
    total += gap[t];
  }
  out.mean_gap = total / static_cast<double>(n);
  // The window's median, not its mean: a few boundary frames where the two paths sit in
  // different states can differ by hundreds of nats, and say nothing about the script.
  const std::size_t w = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, options.window_frames)));
  std::vector<double> window;
  for (std::size_t t = 0; t + w <= n; t += std::max<std::size_t>(1, w / 5)) {
    window.assign(gap.begin() + static_cast<std::ptrdiff_t>(t), gap.begin() + static_cast<std::ptrdiff_t>(t + w));
    std::nth_element(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(w / 2), window.end());
    const double median = window[w / 2];
    if (median > out.worst_gap) {
      out.worst_gap = median;
      out.worst_window_s = audio::frame_time(static_cast<int>(t));
    }
    if (median > options.max_window_gap && out.break_time_s < 0) {
      out.matches = false;
      out.break_time_s = audio::frame_time(static_cast<int>(t));
    }
  }
  if (out.mean_gap > options.max_mean_gap) out.matches = false;
  return out;
}

namespace {

constexpr double kCalibrationMargin = 1.25;
constexpr std::size_t kCalibrationUtterances = 60;
constexpr int kMinCalibrationUtterances = 5;

// The model's calibrated limits (info.json "script_check") in place of the defaults.
ScriptCheckOptions with_model_limits(const hmm::PhoneModel& model, ScriptCheckOptions options) {
  if (!options.model_limits || !model.info.contains("script_check")) return options;
  const nlohmann::json& limits = model.info["script_check"];
  if (limits.contains("max_mean_gap") && limits["max_mean_gap"].is_number())
    options.max_mean_gap = limits["max_mean_gap"].get<double>();
  if (limits.contains("max_window_gap") && limits["max_window_gap"].is_number())
    options.max_window_gap = limits["max_window_gap"].get<double>();
  return options;
}

// Raised above `fallback` only on enough evidence: at least kMinCalibrationUtterances own
// gaps, and wrong scripts that score worse than all of them; never past half-way to the
// best wrong script, so the limit still refuses what the calibration saw refused.
double calibrated_limit(double fallback, int own_count, double own_max, double wrong_min) {
  if (own_count < kMinCalibrationUtterances || wrong_min <= own_max) return fallback;
  return std::max(fallback, std::min(kCalibrationMargin * own_max, 0.5 * (own_max + wrong_min)));
}

// What the check needs of the audio alone, the same for every script of one recording: the
// model adapted to the speaker (when there was enough speech) and free recognition with it.
struct SpeakerPass {
  hmm::HmmSet adapted;  // used when mllr.adapted
  hmm::AdaptationReport mllr;
  std::vector<hmm::FrameState> recognised;
  const hmm::HmmSet& set(const hmm::PhoneModel& model) const { return mllr.adapted ? adapted : model.hmms; }
};

SpeakerPass speaker_pass(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                         const ScriptCheckOptions& options) {
  SpeakerPass out;
  out.recognised = hmm::recognize(model.hmms, model.bigram, features, model.decode);
  if (options.adapt) {
    // Unsupervised, along the recogniser's path: the speaker is normalised without
    // looking at the candidate script, so a wrong script is not fitted by the transform.
    out.adapted = hmm::adapt_means(model.hmms, {&features}, {out.recognised}, options.mllr, &out.mllr);
    if (out.mllr.adapted) out.recognised = hmm::recognize(out.adapted, model.bigram, features, model.decode);
  }
  return out;
}

// align_script once the speaker pass is done.
ScriptAlignment align_after(const hmm::PhoneModel& model, const SpeakerPass& speaker, const Eigen::MatrixXf& features,
                            std::vector<std::string> script, const ScriptCheckOptions& options) {
  // Pauses at punctuation are optional, and only where the recogniser has a pause model.
  if (model.hmms.short_pause_model() < 0) std::erase(script, model.hmms.short_pause_name);
  ScriptAlignment out;
  out.mllr = speaker.mllr;
  const hmm::HmmSet& set = speaker.set(model);
  out.path = hmm::force_align_path(set, features, script);
  // The mean limit was chosen on adapted models; below 1 s of speech only the windows judge.
  ScriptCheckOptions limits = options;
  if (!out.mllr.adapted) limits.max_mean_gap = std::numeric_limits<double>::infinity();
  out.check = check_script(set, features, out.path.frames, speaker.recognised, limits);
  if (!out.check.matches && options.refuse) {
    char why[320];
    if (out.check.break_time_s >= 0) {
      std::snprintf(why, sizeof why, "the script does not match the audio from %.2f s on (the aligned path's median is "
                    "%.1f nats per frame below free recognition there; matching speech stays below %.1f)",
                    out.check.parting_time_s(), out.check.worst_gap, options.max_window_gap);
    } else {
      std::snprintf(why, sizeof why, "the script does not match the audio from %.2f s on (over the whole clip the "
                    "aligned path is %.2f nats per frame below free recognition; matching speech stays below %.1f)",
                    out.check.parting_time_s(), out.check.mean_gap, options.max_mean_gap);
    }
    throw Error(why);
  }
  return out;
}

}  // namespace

nlohmann::json ScriptCheckCalibration::to_json() const {
  return {{"utterances", utterances},       {"adapted", adapted},
          {"own_mean_max", own_mean_max},   {"own_window_max", own_window_max},
          {"wrong_mean_min", wrong_mean_min}, {"wrong_window_min", wrong_window_min},
          {"max_mean_gap", max_mean_gap},   {"max_window_gap", max_window_gap}};
}

ScriptCheckCalibration calibrate_script_check(const hmm::PhoneModel& model,
                                              const std::vector<hmm::TrainingUtterance>& utterances, int threads) {
  const std::size_t n = std::min(utterances.size(), kCalibrationUtterances);
  struct Gaps {
    bool own = false, own_adapted = false, wrong = false;
    ScriptCheck own_check, wrong_check;
  };
  std::vector<Gaps> gaps(n);
  ScriptCheckOptions options;
  options.refuse = false;
  options.model_limits = false;
  parallel_for(n, threads, [&](std::size_t k) {
    const std::size_t i = k * utterances.size() / n;
    const hmm::TrainingUtterance& u = utterances[i];
    const hmm::TrainingUtterance& other = utterances[(i + 1) % utterances.size()];
    // One speaker pass serves both scripts: it depends on the audio alone.
    SpeakerPass speaker;
    try {
      speaker = speaker_pass(model, u.features, options);
    } catch (const Error&) {  // audio the model cannot decode: nothing to learn from it
      return;
    }
    try {
      const ScriptAlignment own = align_after(model, speaker, u.features, u.phones, options);
      gaps[k].own = true;
      gaps[k].own_adapted = own.mllr.adapted;
      gaps[k].own_check = own.check;
    } catch (const Error&) {  // labels the audio cannot hold: nothing to learn from it
    }
    if (&other == &u) return;
    try {
      gaps[k].wrong_check = align_after(model, speaker, u.features, other.phones, options).check;
      gaps[k].wrong = true;
    } catch (const Error&) {  // too many phones for the frames: not a usable wrong script
    }
  });
  ScriptCheckCalibration out;
  double wrong_mean = std::numeric_limits<double>::infinity(), wrong_window = wrong_mean;
  for (const Gaps& g : gaps) {
    if (g.own) {
      ++out.utterances;
      out.own_window_max = std::max(out.own_window_max, g.own_check.worst_gap);
      if (g.own_adapted) ++out.adapted, out.own_mean_max = std::max(out.own_mean_max, g.own_check.mean_gap);
    }
    if (g.wrong) {
      wrong_mean = std::min(wrong_mean, g.wrong_check.mean_gap);
      wrong_window = std::min(wrong_window, g.wrong_check.worst_gap);
    }
  }
  out.wrong_mean_min = std::isfinite(wrong_mean) ? wrong_mean : 0.0;
  out.wrong_window_min = std::isfinite(wrong_window) ? wrong_window : 0.0;
  const ScriptCheckOptions defaults;
  out.max_mean_gap = calibrated_limit(defaults.max_mean_gap, out.adapted, out.own_mean_max, out.wrong_mean_min);
  out.max_window_gap = calibrated_limit(defaults.max_window_gap, out.utterances, out.own_window_max, out.wrong_window_min);
  return out;
}

void check_script_length(std::string_view text, double audio_seconds) {
  const double most = kScriptBytesSlack + kScriptBytesPerSecond * std::max(0.0, audio_seconds);
  if (static_cast<double>(text.size()) > most)
    throw Error("the script is " + std::to_string(text.size()) + " bytes, more than " + std::to_string(audio_seconds) +
                " s of speech can say (at most " + std::to_string(static_cast<long>(most)) + " bytes: " +
                std::to_string(static_cast<int>(kScriptBytesPerSecond)) + " a second + " +
                std::to_string(static_cast<int>(kScriptBytesSlack)) + ")");
}

ScriptAlignment align_script(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                             std::vector<std::string> script, const ScriptCheckOptions& requested) {
  // Every phone but a pause takes a frame at least: a script longer than that cannot be
  // aligned, and saying so costs nothing.
  std::size_t spoken = 0;
  for (const std::string& p : script) spoken += model.hmms.is_pause(model.hmms.find(p)) ? 0 : 1;
  if (spoken > static_cast<std::size_t>(features.rows()))
    throw Error("the script has " + std::to_string(spoken) + " phones, more than the " + std::to_string(features.rows()) +
                " frames of the audio (" + std::to_string(static_cast<double>(features.rows()) / 100.0) + " s): the script is longer than the speech");
  const ScriptCheckOptions options = with_model_limits(model, requested);
  return align_after(model, speaker_pass(model, features, options), features, std::move(script), options);
}

}  // namespace speechface::pipeline

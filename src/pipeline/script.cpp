#include "pipeline/script.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "audio/features.h"
#include "core/error.h"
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

ScriptAlignment align_script(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                             std::vector<std::string> script, const ScriptCheckOptions& options) {
  // Pauses at punctuation are optional, and only where the recogniser has a pause model.
  if (model.hmms.short_pause_model() < 0) std::erase(script, model.hmms.short_pause_name);
  ScriptAlignment out;
  const hmm::HmmSet* set = &model.hmms;
  std::vector<hmm::FrameState> recognised = hmm::recognize(*set, model.bigram, features, model.decode);
  hmm::HmmSet adapted;
  if (options.adapt) {
    // Unsupervised, along the recogniser's path: the speaker is normalised without
    // looking at the candidate script, so a wrong script is not fitted by the transform.
    adapted = hmm::adapt_means(model.hmms, {&features}, {recognised}, options.mllr, &out.mllr);
    if (out.mllr.adapted) {
      set = &adapted;
      recognised = hmm::recognize(*set, model.bigram, features, model.decode);
    }
  }
  out.path = hmm::force_align_path(*set, features, script);
  // The mean limit was chosen on adapted models; below 1 s of speech only the windows judge.
  ScriptCheckOptions limits = options;
  if (!out.mllr.adapted) limits.max_mean_gap = std::numeric_limits<double>::infinity();
  out.check = check_script(*set, features, out.path.frames, recognised, limits);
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

}  // namespace speechface::pipeline

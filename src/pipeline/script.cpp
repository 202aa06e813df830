#include "pipeline/script.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "audio/features.h"
#include "core/error.h"
#include "core/parallel.h"
#include "corpus/espeak_speech.h"
#include "corpus/generate_phones.h"
#include "hmm/decode.h"
#include "hmm/gmm.h"

namespace speechface::pipeline {

std::vector<std::string> phones_of_text(const std::string& text, const std::string& language, bool word_pauses,
                                        const PauseNames& pauses) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw Error("the script is empty");
  const corpus::Language lang = corpus::parse_language(language);
  corpus::EspeakVoice voice;
  voice.name = corpus::espeak_voice_name(lang);
  // espeak-ng's phones come with the default pause names (corpus/generate_phones.h); the
  // script takes the model's.
  const PauseNames espeak;
  std::vector<std::string> phones{pauses.silence};
  bool spoken = false;
  const corpus::EspeakUtterance speech = corpus::synthesize_with_espeak(text, voice);
  for (const corpus::TimedPhone& p : corpus::phones_from_espeak(lang, speech.phonemes, text)) {
    if (espeak.is_pause(p.phone)) {
      if (!pauses.is_pause(phones.back())) phones.push_back(pauses.short_pause);
      continue;
    }
    if (word_pauses && p.word_start && !pauses.is_pause(phones.back())) phones.push_back(pauses.short_pause);
    phones.push_back(p.phone);
    spoken = true;
  }
  if (!spoken) throw Error("the script \"" + text + "\" has nothing espeak-ng can pronounce");
  if (phones.back() == pauses.short_pause) phones.pop_back();
  phones.push_back(pauses.silence);
  return phones;
}

std::vector<std::string> phones_of_transcript(const std::string& text, const words::Pronunciations& dictionary,
                                              std::vector<std::string>* spelled_by_espeak, const PauseNames& pauses) {
  const std::vector<std::string> words = script_words(text);
  if (words.empty()) throw Error("the transcript \"" + text + "\" has no words");
  std::vector<std::string> phones{pauses.silence};
  for (const std::string& w : words) {
    if (phones.size() > 1) phones.push_back(pauses.short_pause);
    if (const auto it = dictionary.entries.find(w); it != dictionary.entries.end()) {
      phones.insert(phones.end(), it->second.begin(), it->second.end());
      continue;
    }
    for (const std::string& p : phones_of_text(w, "en", false, pauses))
      if (!pauses.is_pause(p)) phones.push_back(p);
    if (spelled_by_espeak) spelled_by_espeak->push_back(w);
  }
  phones.push_back(pauses.silence);
  return phones;
}

std::vector<std::string> script_words(const std::string& text) {
  std::vector<std::string> out;
  std::string word;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '\'' || u >= 0x80) {
      word += static_cast<char>(std::tolower(u));
    } else if (!word.empty()) {
      out.push_back(word);
      word.clear();
    }
  }
  if (!word.empty()) out.push_back(word);
  // A quote around a word ('so') is not part of it.
  for (std::string& w : out) {
    while (!w.empty() && w.front() == '\'') w.erase(w.begin());
    while (!w.empty() && w.back() == '\'') w.pop_back();
  }
  std::erase(out, std::string());
  return out;
}

double mean_posterior(const std::vector<words::RecognizedWord>& heard) {
  double sum = 0;
  for (const words::RecognizedWord& w : heard) sum += w.posterior;
  return heard.empty() ? 0.0 : sum / static_cast<double>(heard.size());
}

WordCheck check_script_words(const std::vector<std::string>& script, const std::vector<words::RecognizedWord>& heard,
                             double min_agreement) {
  WordCheck c;
  c.script_words = static_cast<int>(script.size());
  c.heard_words = static_cast<int>(heard.size());
  const std::size_t n = script.size(), m = heard.size();
  // Levenshtein over words, then back along the path to count matches and find where the
  // heard words stop following the script.
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j)
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (script[i - 1] == heard[j - 1].word ? 0 : 1)});
  // The alignment's steps from the start: a match, or a script word / heard word left over.
  enum class Step { match, substitute, script_only, heard_only };
  std::vector<std::pair<Step, std::size_t>> steps;  // with the heard word's index (or the next one's)
  std::size_t i = n, j = m;
  while (i > 0 || j > 0) {
    if (i > 0 && j > 0 && d[i][j] == d[i - 1][j - 1] + (script[i - 1] == heard[j - 1].word ? 0 : 1)) {
      steps.emplace_back(script[i - 1] == heard[j - 1].word ? Step::match : Step::substitute, j - 1);
      --i, --j;
    } else if (i > 0 && d[i][j] == d[i - 1][j] + 1) {
      steps.emplace_back(Step::script_only, j);
      --i;
    } else {
      steps.emplace_back(Step::heard_only, j - 1);
      --j;
    }
  }
  std::reverse(steps.begin(), steps.end());
  const auto time_of = [&](std::size_t h) {
    return m == 0 ? 0.0 : h < m ? heard[h].start_s : heard.back().end_s;
  };
  int run = 0;
  double run_start = -1;
  std::vector<int> matches_from(steps.size() + 1, 0);
  for (std::size_t k = steps.size(); k-- > 0;) matches_from[k] = matches_from[k + 1] + (steps[k].first == Step::match ? 1 : 0);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].first == Step::match) {
      ++c.matched;
      run = 0;
      continue;
    }
    if (run++ == 0) run_start = time_of(steps[k].second);
    if (run > c.longest_run) c.longest_run = run, c.run_s = run_start;
  }
  c.agreement = std::max(n, m) == 0 ? 1.0 : static_cast<double>(c.matched) / static_cast<double>(std::max(n, m));
  c.confidence = mean_posterior(heard);
  c.decides = c.script_words >= kMinWordsToJudge && c.confidence >= kMinWordConfidence;
  c.matches = !c.decides || c.agreement >= min_agreement;
  if (!c.matches) {
    // Where the script's words stop being heard: the first step from which on fewer than a
    // third of the steps are matches.
    for (std::size_t k = 0; k < steps.size() && c.parting_s < 0; ++k)
      if (3 * matches_from[k] < static_cast<int>(steps.size() - k)) c.parting_s = time_of(steps[k].second);
    if (c.parting_s < 0) c.parting_s = time_of(m);
  }
  return c;
}

// With enough words the script's words decide, the frame check only locates: too few of its
// words heard refuses it; enough heard, it passes unless the frames doubt it too and a
// stretch of words is not shared (a missing sentence, an added phrase: kPartingRunWords).
double WordCheck::run_share() const {
  const int most = std::max(script_words, heard_words);
  return longest_run >= kPartingRunWords && most > 0 ? static_cast<double>(longest_run) / most : 0.0;
}

bool WordCheck::parts(bool frames_doubt) const {
  return run_share() >= kPartingRunShareAlone || (frames_doubt && run_share() >= kPartingRunShare);
}

void judge_by_words(const WordCheck& words, bool refuse, ScriptCheck& check) {
  const bool frames_doubt = !check.matches;
  check.matches = words.matches && !words.parts(frames_doubt);
  if (check.matches) return;
  check.break_time_s = words.matches ? words.run_s : words.parting_s;
  if (!refuse) return;
  char why[256];
  if (!words.matches)
    std::snprintf(why, sizeof why, "PocketSphinx hears %d of its %d words (agreement %.2f, at least %.2f needed)",
                  words.matched, words.script_words, words.agreement, kMinWordAgreement);
  else
    std::snprintf(why, sizeof why, "%d words in a row there are not the script's (agreement %.2f elsewhere)",
                  words.longest_run, words.agreement);
  throw Error("the script does not match the audio from " + std::to_string(check.break_time_s).substr(0, 5) +
              " s on: " + why + "; --trust-script aligns to it anyway");
}

ScriptCheck check_script(const hmm::HmmSet& set, const Eigen::MatrixXf& features,
                         const std::vector<hmm::FrameState>& aligned, const std::vector<hmm::FrameState>& recognised,
                         const ScriptCheckOptions& options, NullGaps null) {
  const std::size_t n = std::min({aligned.size(), recognised.size(), static_cast<std::size_t>(features.rows())});
  ScriptCheck out;
  if (n == 0) return out;
  const hmm::GmmScorer scorer(set.pool_gmms());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = features;
  auto score = [&](const hmm::FrameState& f, std::size_t t) {
    return scorer.log_likelihood(set.model(f.model).states.at(static_cast<std::size_t>(f.state)), x.row(static_cast<Eigen::Index>(t)).data());
  };
  // Digital silence (samples exactly zero: LibriSpeech's edited pauses, synthetic voices'
  // leading and trailing silence) gives feature frames identical to their neighbours, which
  // no recorded sound does. The HMMs never saw such frames and free recognition outscores any
  // script's pause there by 10-20 nats a frame; they say nothing about the script, so they
  // count as agreeing (gap 0) and stay out of the mean. A LibriSpeech reader's own script was
  // refused so at a 0.25 s edited pause (docs/benchmarks.md, "The script check against its own null").
  std::vector<double> gap(n, 0.0);
  double total = 0;
  std::size_t informative = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto row = static_cast<Eigen::Index>(t);
    const bool repeated = (t > 0 && features.row(row) == features.row(row - 1)) ||
                          (t + 1 < static_cast<std::size_t>(features.rows()) && features.row(row) == features.row(row + 1));
    if (repeated) continue;
    gap[t] = score(recognised[t], t) - score(aligned[t], t);
    total += gap[t];
    ++informative;
  }
  out.mean_gap = informative > 0 ? total / static_cast<double>(informative) : 0.0;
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
    if (median > options.max_window_gap) {
      out.matches = false;
      if (out.break_time_s < 0) out.break_time_s = audio::frame_time(static_cast<int>(t));
      const int first = static_cast<int>(t), last = static_cast<int>(t + w);
      if (!out.doubted.empty() && out.doubted.back().last >= first) out.doubted.back().last = last;
      else out.doubted.push_back({first, last});
    }
  }
  out.null_mean_gap = null.mean;
  out.null_worst_gap = null.worst;
  const bool near_null = null.mean < 0 || out.mean_gap > options.max_mean_share * null.mean;
  if (out.mean_gap > options.max_mean_gap && near_null) out.matches = false;
  return out;
}

namespace {

constexpr double kCalibrationMargin = 1.25;
constexpr std::size_t kCalibrationUtterances = 60;
constexpr int kMinCalibrationUtterances = 5;

// Raised above `fallback` only on enough evidence: at least kMinCalibrationUtterances own
// gaps, and wrong scripts that score worse than all of them; never past half-way to the
// best wrong script, so the limit still refuses what the calibration saw refused.
double calibrated_limit(double fallback, int own_count, double own_max, double wrong_min) {
  if (own_count < kMinCalibrationUtterances || wrong_min <= own_max) return fallback;
  return std::max(fallback, std::min(kCalibrationMargin * own_max, 0.5 * (own_max + wrong_min)));
}

}  // namespace

ScriptCheckOptions with_model_limits(const hmm::PhoneModel& model, ScriptCheckOptions options) {
  if (!options.model_limits || !model.info.contains("script_check")) return options;
  const nlohmann::json& c = model.info["script_check"];
  auto number = [&](const char* key) -> std::optional<double> {
    return c.contains(key) && c[key].is_number() ? std::optional(c[key].get<double>()) : std::nullopt;
  };
  // A count from a file: held to what an int holds before it becomes one.
  auto count = [&](const char* key) { return static_cast<int>(std::clamp(number(key).value_or(0.0), 0.0, 1e9)); };
  const auto own_mean = number("own_mean_max"), wrong_mean = number("wrong_mean_min");
  const auto own_window = number("own_window_max"), wrong_window = number("wrong_window_min");
  const auto own_share = number("own_share_max"), wrong_share = number("wrong_share_min");
  if (own_mean && wrong_mean)
    options.max_mean_gap = calibrated_limit(options.max_mean_gap, count("adapted"), *own_mean, *wrong_mean);
  else if (const auto limit = number("max_mean_gap"))
    options.max_mean_gap = *limit;
  if (own_window && wrong_window)
    options.max_window_gap = calibrated_limit(options.max_window_gap, count("utterances"), *own_window, *wrong_window);
  else if (const auto limit = number("max_window_gap"))
    options.max_window_gap = *limit;
  if (own_share && wrong_share)
    options.max_mean_share = calibrated_limit(options.max_mean_share, count("shared"), *own_share, *wrong_share);
  return options;
}

namespace {

// What the check needs of the audio alone, the same for every script of one recording: the
// model adapted to the speaker (when there was enough speech) and free recognition with it.
struct SpeakerPass {
  hmm::HmmSet adapted;  // used when mllr.adapted
  hmm::AdaptationReport mllr;
  std::vector<hmm::FrameState> recognised;
  const hmm::HmmSet& set(const hmm::PhoneModel& model) const { return mllr.adapted ? adapted : model.hmms; }
};

SpeakerPass speaker_pass(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                         const ScriptCheckOptions& options, const hmm::DecodedPath* recognised = nullptr) {
  SpeakerPass out;
  out.recognised = recognised ? recognised->frames : hmm::recognize(model.hmms, model.bigram, features, model.decode);
  if (options.adapt) {
    // Unsupervised, along the recogniser's path: the speaker is normalised without
    // looking at the candidate script, so a wrong script is not fitted by the transform.
    out.adapted = hmm::adapt_means(model.hmms, {&features}, {out.recognised}, options.mllr, &out.mllr);
    if (out.mllr.adapted) out.recognised = hmm::recognize(out.adapted, model.bigram, features, model.decode);
  }
  return out;
}

// The recording's null (ScriptCheck::null_mean_gap): the script's phones backwards, pauses
// and all, so that it has the script's phones and length and cannot follow the speech. Not
// measured ({}) when it does not align.
NullGaps null_gaps(const hmm::HmmSet& set, const SpeakerPass& speaker, const Eigen::MatrixXf& features,
                   std::vector<std::string> script, const ScriptCheckOptions& options) {
  std::reverse(script.begin(), script.end());
  try {
    ScriptCheckOptions unlimited = options;
    unlimited.max_mean_gap = unlimited.max_window_gap = std::numeric_limits<double>::infinity();
    const ScriptCheck c =
        check_script(set, features, hmm::force_align_path(set, features, script).frames, speaker.recognised, unlimited);
    return {c.mean_gap, c.worst_gap};
  } catch (const Error&) {
    return {};
  }
}

// align_script once the speaker pass is done.
ScriptAlignment align_after(const hmm::PhoneModel& model, const SpeakerPass& speaker, const Eigen::MatrixXf& features,
                            std::vector<std::string> script, const ScriptCheckOptions& options) {
  // Pauses at punctuation are optional, and only where the recogniser has a pause model.
  if (model.hmms.short_pause_model() < 0) std::erase(script, model.hmms.pauses.short_pause);
  ScriptAlignment out;
  out.mllr = speaker.mllr;
  const hmm::HmmSet& set = speaker.set(model);
  out.path = hmm::force_align_path(set, features, script);
  // The mean limit was chosen on adapted models; below 1 s of speech only the windows judge.
  ScriptCheckOptions limits = options;
  if (!out.mllr.adapted) limits.max_mean_gap = std::numeric_limits<double>::infinity();
  const NullGaps null = std::isfinite(limits.max_mean_gap) ? null_gaps(set, speaker, features, script, options) : NullGaps{};
  out.check = check_script(set, features, out.path.frames, speaker.recognised, limits, null);
  if (!out.check.matches && options.refuse) {
    char why[480];
    if (out.check.break_time_s >= 0) {
      std::snprintf(why, sizeof why, "the script does not match the audio from %.2f s on (the aligned path's median is "
                    "%.1f nats per frame below free recognition there; matching speech stays below %.1f)",
                    out.check.parting_time_s(), out.check.worst_gap, options.max_window_gap);
    } else {
      char share[96] = "";
      if (out.check.null_mean_gap > 0)
        std::snprintf(share, sizeof share, ", %.0f %% of what the script read backwards falls (matching speech: under %.0f %%)",
                      100.0 * out.check.mean_share(), 100.0 * limits.max_mean_share);
      std::snprintf(why, sizeof why, "the script does not match the audio from %.2f s on (over the whole clip the "
                    "aligned path is %.2f nats per frame below free recognition%s; matching speech stays below %.1f)",
                    out.check.parting_time_s(), out.check.mean_gap, share, limits.max_mean_gap);
    }
    throw Error(why);
  }
  return out;
}

}  // namespace

std::string ScriptCheckCalibration::summary() const {
  char text[400];
  std::snprintf(text, sizeof text,
                "script check calibrated on %d held-out utterances with their own labels: largest gap %.2f (mean, %d "
                "adapted) / %.2f (window) nats/frame, share of the null %.2f -> limits %.2f / %.2f / %.2f; with "
                "another's labels at least %.2f / %.2f / %.2f",
                utterances, own_mean_max, adapted, own_window_max, own_share_max, max_mean_gap, max_window_gap,
                max_mean_share, wrong_mean_min, wrong_window_min, wrong_share_min);
  return text;
}

nlohmann::json ScriptCheckCalibration::to_json() const {
  return {{"utterances", utterances},       {"adapted", adapted},
          {"own_mean_max", own_mean_max},   {"own_window_max", own_window_max},
          {"wrong_mean_min", wrong_mean_min}, {"wrong_window_min", wrong_window_min},
          {"max_mean_gap", max_mean_gap},   {"max_window_gap", max_window_gap},
          {"shared", shared},               {"own_share_max", own_share_max},
          {"wrong_share_min", wrong_share_min}, {"max_mean_share", max_mean_share},
          {"skipped", skipped}};
}

ScriptCheckCalibration calibrate_script_check(const hmm::PhoneModel& model,
                                              const std::vector<hmm::TrainingUtterance>& utterances, int threads) {
  const std::size_t n = std::min(utterances.size(), kCalibrationUtterances);
  struct Gaps {
    bool own = false, own_adapted = false, wrong = false;
    ScriptCheck own_check, wrong_check;
    std::string skipped;  // why this utterance was left out, when it was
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
    } catch (const Error& e) {  // audio the model cannot decode: nothing to learn from it
      gaps[k].skipped = u.name + ": not decoded (" + e.what() + ")";
      return;
    }
    try {
      const ScriptAlignment own = align_after(model, speaker, u.features, u.phones, options);
      gaps[k].own = true;
      gaps[k].own_adapted = own.mllr.adapted;
      gaps[k].own_check = own.check;
    } catch (const Error& e) {  // labels the audio cannot hold: nothing to learn from it
      gaps[k].skipped = u.name + ": its labels do not align (" + e.what() + ")";
    }
    if (&other == &u) return;
    try {
      gaps[k].wrong_check = align_after(model, speaker, u.features, other.phones, options).check;
      gaps[k].wrong = true;
    } catch (const Error&) {  // too many phones for the frames: not a usable wrong script
    }
  });
  ScriptCheckCalibration out;
  double wrong_mean = std::numeric_limits<double>::infinity(), wrong_window = wrong_mean, wrong_share = wrong_mean;
  for (const Gaps& g : gaps) {
    if (!g.skipped.empty()) out.skipped.push_back(g.skipped);
    if (g.own) {
      ++out.utterances;
      out.own_window_max = std::max(out.own_window_max, g.own_check.worst_gap);
      if (g.own_adapted) ++out.adapted, out.own_mean_max = std::max(out.own_mean_max, g.own_check.mean_gap);
      if (g.own_adapted && g.own_check.null_mean_gap > 0)
        ++out.shared, out.own_share_max = std::max(out.own_share_max, g.own_check.mean_share());
    }
    if (g.wrong) {
      wrong_mean = std::min(wrong_mean, g.wrong_check.mean_gap);
      wrong_window = std::min(wrong_window, g.wrong_check.worst_gap);
      if (g.wrong_check.null_mean_gap > 0) wrong_share = std::min(wrong_share, g.wrong_check.mean_share());
    }
  }
  out.wrong_mean_min = std::isfinite(wrong_mean) ? wrong_mean : 0.0;
  out.wrong_window_min = std::isfinite(wrong_window) ? wrong_window : 0.0;
  out.wrong_share_min = std::isfinite(wrong_share) ? wrong_share : 0.0;
  const ScriptCheckOptions defaults;
  out.max_mean_gap = calibrated_limit(defaults.max_mean_gap, out.adapted, out.own_mean_max, out.wrong_mean_min);
  out.max_window_gap = calibrated_limit(defaults.max_window_gap, out.utterances, out.own_window_max, out.wrong_window_min);
  out.max_mean_share = calibrated_limit(defaults.max_mean_share, out.shared, out.own_share_max, out.wrong_share_min);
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
                             std::vector<std::string> script, const ScriptCheckOptions& requested,
                             const hmm::DecodedPath* recognised) {
  // Every phone but a pause takes a frame at least: a script longer than that cannot be
  // aligned, and saying so costs nothing.
  std::size_t spoken = 0;
  for (const std::string& p : script) spoken += model.hmms.is_pause(model.hmms.find(p)) ? 0 : 1;
  if (spoken > static_cast<std::size_t>(features.rows()))
    throw Error("the script has " + std::to_string(spoken) + " phones, more than the " + std::to_string(features.rows()) +
                " frames of the audio (" + std::to_string(static_cast<double>(features.rows()) / 100.0) + " s): the script is longer than the speech");
  const ScriptCheckOptions options = with_model_limits(model, requested);
  return align_after(model, speaker_pass(model, features, options, recognised), features, std::move(script), options);
}

ScriptAlignment align_script_with_words(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                                        std::vector<std::string> script, const std::vector<std::string>& script_words,
                                        const std::vector<words::RecognizedWord>& heard,
                                        const ScriptCheckOptions& options, WordCheck* word_check,
                                        const hmm::DecodedPath* recognised) {
  const WordCheck words = check_script_words(script_words, heard);
  if (word_check) *word_check = words;
  ScriptCheckOptions frames = options;
  if (words.decides) frames.refuse = false;  // the words decide below
  ScriptAlignment aligned = align_script(model, features, std::move(script), frames, recognised);
  if (words.decides) judge_by_words(words, options.refuse, aligned.check);
  return aligned;
}

}  // namespace speechface::pipeline

// Transcript-guided animation: when the script is known (the usual case for an animator),
// its phones come from espeak-ng (the corpus generator's phone mapping) and the audio is
// force-aligned to them instead of recognised. A script that does not belong to the audio
// is caught by comparing the aligned path's acoustic log-likelihood with free recognition's,
// frame by frame: where the text and speech part, the forced path is dragged through wrong
// phones and falls far below what the recogniser finds.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/phones.h"
#include "hmm/adaptation.h"
#include "hmm/decode.h"
#include "hmm/hmm_set.h"
#include "hmm/phone_model.h"
#include "hmm/train.h"
#include "words/word_recognizer.h"

namespace speechface::pipeline {

// The phones espeak-ng reads in `text` (UTF-8; numbers and punctuation as espeak reads
// them; a pause at punctuation becomes the short pause), with the silence at both ends, by
// `pauses`' names (the model's: a model trained on silB / pau aligns to its own). `language`
// en | ja. `word_pauses` puts a short pause between any two words as well (a tee model: the
// alignment may give it no frame). Throws Error for an empty or unpronounceable text.
std::vector<std::string> phones_of_text(const std::string& text, const std::string& language,
                                        bool word_pauses = false, const PauseNames& pauses = {});

// The phones of an English transcript (what a reader said, words separated by spaces, as
// LibriSpeech's), for training HMMs on speech without phone labels: each word's first
// pronunciation in `dictionary` (PocketSphinx's cmudict: ARPAbet without stress), espeak-ng's
// (phones_of_text) for a word it lacks; the silence at both ends and the short pause between
// words (a tee model: training may give it no frame), by `pauses`' names. Words spelled by
// espeak-ng are added to `spelled_by_espeak` when given. Throws Error for a transcript
// without words.
std::vector<std::string> phones_of_transcript(const std::string& text, const words::Pronunciations& dictionary,
                                              std::vector<std::string>* spelled_by_espeak = nullptr,
                                              const PauseNames& pauses = {});

// A script can say only so much in `audio_seconds`: at most kScriptBytesPerSecond bytes a
// second (fast English is 15-20 characters a second, Japanese kana 3 bytes each, 8-10 a
// second) plus kScriptBytesSlack. Checked before espeak-ng reads it, so a megabyte of text
// for a 2 s recording is refused at once, not after minutes of alignment. Throws Error.
inline constexpr double kScriptBytesPerSecond = 100.0;
inline constexpr double kScriptBytesSlack = 1000.0;
void check_script_length(std::string_view text, double audio_seconds);

// What `animate --text`, `hmm align --text` and scenes use: on 30 LJ Speech clips with their
// own text the worst window's gap never rises with word pauses and falls on 5 (to 0 on 3),
// and every one of 30 wrong texts is still refused (11.3-21.3 > 8; docs/benchmarks.md).
inline constexpr bool kDefaultWordPauses = true;

struct ScriptCheckOptions {
  // Median per-frame log-likelihood gap (recognised - aligned, nats) in a window above which
  // the script is taken not to match. Chosen on 30 LJ Speech clips of ../shared (the shipped
  // model's training voice) with their own and with another clip's text: own texts peak at
  // 0-5.0, other texts at 11.4-24.7 (docs/benchmarks.md); 8 sits between. The two own texts
  // over it really differ from the speech ("e.g." read as "for example", "Messrs.").
  double max_window_gap = 8.0;
  int window_frames = 50;  // 0.5 s
  // The whole clip's mean gap catches a wrong text whose mismatch is spread too thinly to
  // fill a window. It refuses when the mean is over `max_mean_gap` and over `max_mean_share`
  // of the recording's null (ScriptCheck::null_mean_gap): how far a script that cannot match,
  // this one's phones backwards, falls below free recognition on this voice with this model.
  // The absolute limit alone (3.4, chosen on the shipped model's voices) could not hold across
  // voices: a voice the HMMs follow poorly scores every script far below free recognition,
  // right or wrong; the share measures that per recording. On the 251 LibriSpeech readers of
  // ../shared (tools/bench/script_check_null.sh, .py) own scripts' shares are at most 0.23
  // (median 0.07), another reader's at least 0.70 (5th percentile 0.89). Both limits chosen by
  // 10-fold cross-validation over those speakers on a grid (fewest errors, ties to the middle
  // of the best range): every fold chose 2.0 and 0.55 (docs/benchmarks.md, "The script check
  // against its own null"), and chose them again when `animate` came to check scripts on
  // VTLN-warped features ("VTLN in the script check"). Applied only when the speaker
  // adaptation ran (1 s of speech or more), as they were chosen. A model's calibration
  // (calibrate_script_check) may raise them.
  double max_mean_gap = 2.0;
  double max_mean_share = 0.55;
  // Adapt the means to the speaker by MLLR before the check and the final alignment,
  // unsupervised (along free recognition's path, not the candidate script's, so that a wrong
  // script is not fitted by the transform): a voice far from the training voice then looks
  // less like a wrong script. Needs 1 s of speech (hmm::AdaptationOptions::min_frames);
  // below it the unadapted model checks.
  bool adapt = true;
  hmm::AdaptationOptions mllr;
  // False: a script the check doubts is aligned anyway and ScriptCheck::matches says so (for
  // a user who knows the script is right: `--trust-script`); true: it is an Error.
  bool refuse = true;
  // Take the two limits from the model when `hmm train` calibrated them (info.json's
  // "script_check", calibrate_script_check); the ones above are for models without.
  bool model_limits = true;
};

struct ScriptCheck {
  bool matches = true;
  double mean_gap = 0;       // over the whole utterance, nats per frame
  double worst_gap = 0;      // of the worst window
  double worst_window_s = 0; // where the worst window starts
  // The mean gap of the script's phones in reverse order, aligned to the same audio by the
  // same (adapted) model: a script of the same phones and length that cannot match. < 0: not
  // measured (no mean criterion: under 1 s of speech, or the reversed script did not align).
  double null_mean_gap = -1;
  double null_worst_gap = -1;  // the null's worst window, reported beside it
  double mean_share() const { return null_mean_gap > 0 ? mean_gap / null_mean_gap : 0.0; }
  double break_time_s = -1;  // start of the first window over the limit; < 0 when none
  // The frames of the windows over the window limit, overlapping windows merged: where the
  // script (or the heard words) and the audio part, [first, last) feature frames.
  struct Stretch {
    int first = 0, last = 0;
  };
  std::vector<Stretch> doubted;

  // Where audio and script part: the first window over its limit, else (a mismatch spread
  // too thinly for any window, caught by the mean) the worst window.
  double parting_time_s() const { return break_time_s >= 0 ? break_time_s : worst_window_s; }
};

// The word-level view of a script (issue 36). The frame check compares our HMMs' scores,
// whose scale moves with the voice: on speakers the model never heard it refused one right
// script in five and let one wrong script in three through. PocketSphinx's words come from
// a speaker-independent model and a language model, so how many of the script's words the
// audio is heard to say is a measure that holds across voices (docs/benchmarks.md, "The
// script check on any voice"). Agreement = words matched in a Levenshtein alignment of the
// script's words to the heard ones, over the larger of the two counts: a script missing a
// sentence, or another recording's script, both fall.
struct WordCheck {
  int script_words = 0, heard_words = 0, matched = 0;
  double agreement = 0;     // matched / max(script_words, heard_words)
  double confidence = 0;    // the heard words' mean posterior: how well PocketSphinx follows the voice
  // Enough script words, and a voice PocketSphinx follows, for the agreement to judge (else
  // the frame check does: synthetic voices such as espeak-ng's, which the shipped HMMs know
  // and PocketSphinx mishears, stay with it).
  bool decides = false;
  bool matches = true;
  double parting_s = -1;    // where the script's words stop being heard; < 0: nowhere
  // The longest stretch of words in a row that script and speech do not share (a sentence
  // missing from the script, a phrase added to it), and where it starts.
  int longest_run = 0;
  double run_s = -1;
  // The longest stretch as a share of the words (of the larger side), when it is at least
  // kPartingRunWords words long; 0 otherwise.
  double run_share() const;
  // Script and speech part: the stretch is kPartingRunShare of the words and the frame check
  // doubts the script too, or it is kPartingRunShareAlone of them. On 91 LibriSpeech readers
  // an own script's longest stretch is a median 0.11 of its words (95th percentile 0.33,
  // largest 0.44); a script cut in half leaves a median 0.50.
  bool parts(bool frames_doubt) const;
};
inline constexpr int kPartingRunWords = 4;
inline constexpr double kPartingRunShare = 0.3, kPartingRunShareAlone = 0.45;
// Agreement below this refuses the script, chosen by 10-fold cross-validation over the
// LibriSpeech speakers of ../shared that pass the gate below, own scripts against another's
// (tools/bench/script_check_words.py, docs/benchmarks.md); from kMinWordsToJudge words on.
// It is PocketSphinx's measure, not the HMMs': one limit for every model.
inline constexpr double kMinWordAgreement = 0.28;
inline constexpr int kMinWordsToJudge = 4;
// The words judge only where PocketSphinx follows the voice: a mean word posterior of at
// least this. espeak-ng's voices, which it mishears (own scripts' agreement 0-0.38), reach
// at most 0.54; flite's, which it hears well, 0.40-0.92; 197 of the 251 LibriSpeech readers
// pass it (tools/bench/script_check_words.py, docs/benchmarks.md).
inline constexpr double kMinWordConfidence = 0.56;
// The heard words' mean posterior (0 without words).
double mean_posterior(const std::vector<words::RecognizedWord>& heard);
// The script's words as PocketSphinx spells them: lower case, letters, digits and
// apostrophes; anything else separates words.
std::vector<std::string> script_words(const std::string& text);
WordCheck check_script_words(const std::vector<std::string>& script, const std::vector<words::RecognizedWord>& heard,
                             double min_agreement = kMinWordAgreement);

// With enough words (words.decides) the words judge and the frame check only locates: too
// few of the script's words heard refuses it; enough heard, it passes unless the frames doubt
// it too and a stretch of kPartingRunWords words is not shared (a missing sentence, an added
// phrase). Sets check.matches and break_time_s; throws Error with `refuse` when it fails.
void judge_by_words(const WordCheck& words, bool refuse, ScriptCheck& check);

// The recording's null (ScriptCheck::null_mean_gap, null_worst_gap); < 0: not measured.
struct NullGaps {
  double mean = -1, worst = -1;
};
// `aligned` and `recognised`: the state per frame of the same features. `null`: without one
// the mean criterion is the absolute limit alone.
ScriptCheck check_script(const hmm::HmmSet& set, const Eigen::MatrixXf& features,
                         const std::vector<hmm::FrameState>& aligned, const std::vector<hmm::FrameState>& recognised,
                         const ScriptCheckOptions& options = {}, NullGaps null = {});

struct ScriptAlignment {
  hmm::DecodedPath path;  // the state per feature frame, and the phones
  ScriptCheck check;
  hmm::AdaptationReport mllr;  // the adaptation before the check (adapted, or why not)
};

// Limits that fit a model's own speech. The defaults above were chosen on the shipped
// model; a model trained on little data scores even matching speech lower (a few words'
// model: 3.7 nats/frame on its own words) and would refuse its own scripts. Each of
// `utterances` (at most 60, spread evenly) is checked against its own labels and against
// the next utterance's. A limit rises above its default to 1.25 x the largest own-label gap
// (labels fit a model better than espeak-ng's reading of a text), but at most half-way to
// the smallest wrong-label gap, and only from 5 or more own gaps (the mean's: from clips
// long enough to adapt) that every wrong script's exceeds; else the default stays.
// `hmm train` runs it on the utterances it holds out, with the model not trained on them.
// The share of the null rises the same way, on the own labels' largest share and the wrong
// labels' smallest. The evidence is kept with the limits, and a model's limits are worked out
// from it again when it is loaded (with_model_limits), so a later change of the defaults
// reaches models calibrated before it.
struct ScriptCheckCalibration {
  int utterances = 0;                  // checked with their own labels
  int adapted = 0;                     // of those, long enough for the mean criterion
  double own_mean_max = 0, own_window_max = 0;
  double wrong_mean_min = 0, wrong_window_min = 0;  // another utterance's labels; 0: none fitted
  int shared = 0;                      // adapted own checks whose null was measured
  double own_share_max = 0, wrong_share_min = 0;    // mean / null
  double max_mean_gap = 0, max_window_gap = 0;      // the limits
  double max_mean_share = 0;
  // Utterances left out, each with why (audio the model cannot decode, labels the audio
  // cannot hold): said, not dropped in silence (issue 33).
  std::vector<std::string> skipped;
  nlohmann::json to_json() const;
  std::string summary() const;  // one line for the user: on what, the gaps seen, the limits
};
ScriptCheckCalibration calibrate_script_check(const hmm::PhoneModel& model,
                                              const std::vector<hmm::TrainingUtterance>& utterances, int threads = 0);

// The limits `model` checks scripts with: `options`' unless `hmm train` calibrated the model
// (info.json "script_check") and options.model_limits; then each is worked out again from the
// evidence the calibration kept (calibrated_limit on today's defaults, so a later change of
// them reaches models calibrated before it), or, for a calibration that kept none, as written.
ScriptCheckOptions with_model_limits(const hmm::PhoneModel& model, ScriptCheckOptions options = {});

// Force-aligns `features` to `script` (phones_of_text; its pauses are dropped where the set
// has no pause model) after adapting to the speaker (options.adapt), then checks the path
// against free recognition with the same model. A script that does not match throws Error
// saying from what time on and by how much (unless !options.refuse). `recognised`: `model`'s
// unadapted free recognition of `features` when the caller has it (hmm::Hearing), not decoded
// again.
ScriptAlignment align_script(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                             std::vector<std::string> script, const ScriptCheckOptions& options = {},
                             const hmm::DecodedPath* recognised = nullptr);

// align_script and the word check together, for an English script: `script_words` are its
// words (script_words of the text), `heard` what PocketSphinx heard in the same recording.
// Where the words decide (WordCheck::decides) they judge (judge_by_words, which throws with
// options.refuse); else the frame check alone, as align_script. *word_check gets the words'
// verdict when given.
ScriptAlignment align_script_with_words(const hmm::PhoneModel& model, const Eigen::MatrixXf& features,
                                        std::vector<std::string> script, const std::vector<std::string>& script_words,
                                        const std::vector<words::RecognizedWord>& heard,
                                        const ScriptCheckOptions& options = {}, WordCheck* word_check = nullptr,
                                        const hmm::DecodedPath* recognised = nullptr);

}  // namespace speechface::pipeline

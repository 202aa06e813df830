#include "corpus/corpus_check.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "core/error.h"
#include "core/phones.h"
#include "hmm/labels.h"
#include "markers/gaps.h"
#include "markers/markers.h"
#include "core/text_fields.h"

namespace speechface::corpus {

namespace fs = std::filesystem;

namespace {

// Thresholds (docs/marker-formats.md).
constexpr double kFeatureFrame = 0.010;         // s: labels may end within one 100 Hz frame of the audio
constexpr double kLabelErrorSeconds = 0.100;    // labels further off than this are wrong
constexpr double kMarkerErrorSeconds = 0.250;   // markers further off than this belong to another take
constexpr int kMarkerWarningFrames = 2;         // a couple of frames of start/stop slack is normal
constexpr size_t kGapWarningsPerUtterance = 3;  // then a count

struct AudioFacts {
  double seconds = 0;
  int rate = 0;
  int channels = 0;
};

AudioFacts read_audio_facts(const fs::path& path) {
  SF_INFO info{};
  const std::unique_ptr<SNDFILE, decltype(&sf_close)> file(sf_open(path.c_str(), SFM_READ, &info), &sf_close);
  if (!file) fail_in_file(path, std::string("cannot read as audio: ") + sf_strerror(nullptr));
  if (info.samplerate <= 0) fail_in_file(path, "the audio header gives no sample rate");
  return {static_cast<double>(info.frames) / info.samplerate, info.samplerate, info.channels};
}

struct LabelFacts {
  std::optional<double> end_seconds;  // none for labels without times
  std::vector<std::string> phones;    // stress folded, as training reads them
};

// Through the one label reader (hmm/labels.h), so `corpus check` accepts exactly what
// training reads: HTK .lab in 100 ns units or in seconds, state-level labels, untimed phone
// lines, Praat TextGrids long or short.
LabelFacts read_label_facts(const fs::path& path, const PauseNames& pauses) {
  LabelFacts facts;
  for (const hmm::Label& l : hmm::read_labels(path, pauses)) {
    if (l.end >= 0) facts.end_seconds = std::max(facts.end_seconds.value_or(0.0), static_cast<double>(l.end) * 1e-7);
    if (l.state > 0 && !facts.phones.empty()) continue;  // a later state of a state-level label's phone
    facts.phones.push_back(hmm::fold_stress(l.name));
  }
  if (facts.phones.empty()) fail_in_file(path, "no labels: expected 'start end phone' lines");
  return facts;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", s);
  return text;
}

class Checker {
 public:
  Checker(const Corpus& corpus, const CheckOptions& options, CheckReport& report)
      : corpus_(corpus), options_(options), report_(report), pauses_(PauseNames::from_silence_phones(corpus.silence_phones)) {
    for (const auto& names : {corpus.face_markers, corpus.head_markers})
      corpus_markers_.insert(corpus_markers_.end(), names.begin(), names.end());
  }

  void utterance(const std::string& name, const std::string& set) {
    UtteranceSummary summary;
    summary.name = name;
    summary.set = set;
    bool have_audio = false, have_labels = false, have_markers = false, label_times = false;
    try {
      const AudioFacts audio = read_audio_facts(corpus_.wav(name));
      summary.audio_seconds = audio.seconds;
      summary.audio_rate = audio.rate;
      if (audio.channels != 1)
        warn(corpus_.wav(name).string() + ": " + std::to_string(audio.channels) + " channels: expected mono speech");
      have_audio = true;
    } catch (const Error& e) {
      report_.errors.push_back(e.what());
    }
    try {
      const LabelFacts labels = read_label_facts(corpus_.lab(name), pauses_);
      label_times = labels.end_seconds.has_value();
      summary.label_end_seconds = labels.end_seconds.value_or(0.0);
      phones_[set].insert(labels.phones.begin(), labels.phones.end());
      for (const std::string& phone : labels.phones) phone_users_[set][phone].insert(name);
      if (std::all_of(labels.phones.begin(), labels.phones.end(), [&](const std::string& p) { return is_silence(p); }))
        warn(corpus_.lab(name).string() + ": only silence phones: nothing is said in this utterance");
      if (set == "train" && corpus_.base_face == "leading-silence" && !is_silence(labels.phones.front()))
        warn(corpus_.lab(name).string() + ": starts with '" + labels.phones.front() +
             "', not a silence phone: it adds nothing to the closed-mouth base face");
      have_labels = true;
    } catch (const Error& e) {
      report_.errors.push_back(e.what());
    }
    try {
      check_markers(name, summary);
      have_markers = true;
    } catch (const Error& e) {
      report_.errors.push_back(e.what());
    }
    if (have_audio && have_labels && label_times) {
      const double off = summary.label_end_seconds - summary.audio_seconds;
      const std::string what = corpus_.lab(name).string() + ": labels end at " + seconds(summary.label_end_seconds) +
                               ", the audio at " + seconds(summary.audio_seconds);
      if (std::abs(off) > kLabelErrorSeconds) report_.errors.push_back(what);
      else if (std::abs(off) > kFeatureFrame + 1e-6) warn(what);
    }
    if (have_audio && have_markers) {
      const double off = summary.marker_seconds - summary.audio_seconds;
      const std::string what = corpus_.markers(name).string() + ": markers last " + seconds(summary.marker_seconds) +
                               ", the audio " + seconds(summary.audio_seconds);
      if (std::abs(off) > kMarkerErrorSeconds) report_.errors.push_back(what);
      else if (std::abs(off) > kMarkerWarningFrames / summary.marker_rate + 1e-9) warn(what);
    }
    report_.utterances.push_back(summary);
  }

  void finish() {
    std::set<double> marker_rates;
    for (const UtteranceSummary& u : report_.utterances)
      if (u.marker_rate > 0) marker_rates.insert(u.marker_rate);
    if (marker_rates.size() > 1) {
      std::string rates;
      for (double r : marker_rates) rates += (rates.empty() ? "" : ", ") + text::format_exact(r) + " Hz";
      warn("marker rates differ between utterances (" + rates + "): they are resampled to one rate");
    }
    const std::set<std::string>& train = phones_["train"];
    report_.training_phones.assign(train.begin(), train.end());
    for (const auto& [phone, users] : phone_users_["test"]) {
      if (train.count(phone)) continue;
      warn("phone '" + phone + "' of the test labels (" + *users.begin() + (users.size() > 1 ? ", ..." : "") +
           ") never occurs in the training labels: no model for it");
    }
    bool any_silence = false;
    for (const std::string& s : corpus_.silence_phones) any_silence = any_silence || train.count(s);
    if (!train.empty() && !any_silence)
      warn("none of the silence phones (corpus.toml silence_phones) occurs in the training labels");
    std::set<std::string> test(corpus_.test.begin(), corpus_.test.end());
    for (const std::string& utt : corpus_.train)
      if (test.count(utt)) warn("utterance '" + utt + "' is in both train.list and test.list: the open test is not open");
  }

 private:
  bool is_silence(const std::string& phone) const {
    return std::find(corpus_.silence_phones.begin(), corpus_.silence_phones.end(), phone) != corpus_.silence_phones.end();
  }
  void warn(std::string message) { report_.warnings.push_back(std::move(message)); }

  void check_markers(const std::string& name, UtteranceSummary& summary) {
    const fs::path path = corpus_.markers(name);
    const markers::MarkerData data = markers::read_markers(path);
    summary.marker_rate = data.rate;
    summary.marker_frames = data.frames;
    summary.marker_seconds = data.duration();
    // Only the corpus's markers matter; a file may carry more.
    markers::MarkerData used;
    used.rate = data.rate;
    std::vector<int> columns;
    std::string missing;
    for (const std::string& marker : corpus_markers_) {
      const int index = data.marker_index(marker);
      if (index < 0) missing += (missing.empty() ? "'" : ", '") + marker + "'";
      columns.push_back(index);
      used.labels.push_back(marker);
    }
    if (!missing.empty()) fail_in_file(path, "lacks the corpus.toml markers " + missing);
    used.resize(data.frames);
    for (int f = 0; f < data.frames; ++f)
      for (size_t m = 0; m < columns.size(); ++m) used.at(f, static_cast<int>(m)) = data.at(f, columns[m]);

    const int max_gap = std::max(1, static_cast<int>(std::lround(options_.max_gap_seconds * data.rate)));
    size_t reported = 0;
    for (const markers::Gap& gap : markers::find_gaps(used)) {
      summary.gap_frames += gap.length;
      if (!gap.at_edge && gap.length <= max_gap) continue;
      ++summary.long_gaps;
      if (reported++ < kGapWarningsPerUtterance)
        warn(path.string() + ": marker '" + used.labels[static_cast<size_t>(gap.marker)] + "' missing for " +
             std::to_string(gap.length) + " frames from frame " + std::to_string(data.first_frame + gap.start) +
             (gap.at_edge ? " (at the edge of the take)" : "") + ": too long to interpolate");
    }
    if (reported > kGapWarningsPerUtterance)
      warn(path.string() + ": " + std::to_string(reported - kGapWarningsPerUtterance) + " more long gaps");
    int unstable = 0;
    const int heads = static_cast<int>(corpus_.head_markers.size());
    for (int f = 0; f < data.frames; ++f) {
      int seen = 0;
      for (int h = 0; h < heads; ++h) seen += used.valid(f, static_cast<int>(corpus_.face_markers.size()) + h);
      unstable += seen < 3;
    }
    if (unstable > 0)
      warn(path.string() + ": " + std::to_string(unstable) +
           " frames see fewer than 3 head markers: they cannot be stabilised and are dropped");
  }

  const Corpus& corpus_;
  const CheckOptions& options_;
  CheckReport& report_;
  const PauseNames pauses_;
  std::vector<std::string> corpus_markers_;
  std::map<std::string, std::set<std::string>> phones_;
  std::map<std::string, std::map<std::string, std::set<std::string>>> phone_users_;
};

}  // namespace

CheckReport check_corpus(const Corpus& corpus, const CheckOptions& options) {
  CheckReport report;
  report.corpus = corpus.name;
  report.language = corpus.language;
  report.train = static_cast<int>(corpus.train.size());
  report.test = static_cast<int>(corpus.test.size());
  Checker checker(corpus, options, report);
  for (const std::string& utt : corpus.train) checker.utterance(utt, "train");
  for (const std::string& utt : corpus.test) checker.utterance(utt, "test");
  checker.finish();
  return report;
}

nlohmann::json CheckReport::to_json() const {
  std::set<double> marker_rates;
  std::set<int> audio_rates;
  double audio_total = 0;
  long gap_entries = 0, long_gaps = 0;
  nlohmann::json utts = nlohmann::json::array();
  for (const UtteranceSummary& u : utterances) {
    if (u.marker_rate > 0) marker_rates.insert(u.marker_rate);
    if (u.audio_rate > 0) audio_rates.insert(u.audio_rate);
    audio_total += u.audio_seconds;
    gap_entries += u.gap_frames;
    long_gaps += u.long_gaps;
    utts.push_back({{"name", u.name},
                    {"set", u.set},
                    {"audio_seconds", u.audio_seconds},
                    {"audio_rate", u.audio_rate},
                    {"label_end_seconds", u.label_end_seconds},
                    {"marker_seconds", u.marker_seconds},
                    {"marker_rate", u.marker_rate},
                    {"marker_frames", u.marker_frames},
                    {"gap_frames", u.gap_frames},
                    {"long_gaps", u.long_gaps}});
  }
  return {{"corpus", corpus},
          {"language", language},
          {"train", train},
          {"test", test},
          {"audio_seconds", audio_total},
          {"marker_rates", marker_rates},
          {"audio_rates", audio_rates},
          {"training_phones", training_phones},
          {"gap_entries", gap_entries},
          {"long_gaps", long_gaps},
          {"utterances", utts},
          {"errors", errors},
          {"warnings", warnings},
          {"ok", ok()}};
}

std::string CheckReport::to_text() const {
  const nlohmann::json j = to_json();
  std::string text = "corpus " + corpus + " (" + language + "): " + std::to_string(train) + " training, " +
                     std::to_string(test) + " test utterances, " + seconds(j["audio_seconds"].get<double>()) +
                     " of audio\n";
  text += "marker rates (Hz): " + j["marker_rates"].dump() + ", audio rates (Hz): " + j["audio_rates"].dump() + "\n";
  text += std::to_string(training_phones.size()) + " phones in the training labels\n";
  text += "missing marker entries (NaN): " + j["gap_entries"].dump() + ", of them in long gaps: " +
          j["long_gaps"].dump() + " gaps\n";
  for (const std::string& e : errors) text += "error: " + e + "\n";
  for (const std::string& w : warnings) text += "warning: " + w + "\n";
  text += std::to_string(errors.size()) + " errors, " + std::to_string(warnings.size()) + " warnings\n";
  return text;
}

}  // namespace speechface::corpus

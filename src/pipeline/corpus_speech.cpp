#include "pipeline/corpus_speech.h"

#include <algorithm>
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "core/parallel.h"
#include "audio/audio.h"
#include "audio/features.h"
#include "hmm/decode.h"
#include "hmm/labels.h"
#include "pipeline/script.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

namespace {

// A recording's phones: phones/NAME.txt (a sequence), else lab/NAME.lab; empty when neither.
fs::path ljspeech_labels(const fs::path& dir, const std::string& name) {
  for (fs::path labels : {dir / "phones" / (name + ".txt"), dir / "lab" / (name + ".lab")})
    if (fs::exists(labels)) return labels;
  return {};
}

hmm::UtteranceFiles ljspeech_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "wav")) {
    if (e.path().extension() != ".wav") continue;
    const std::string n = e.path().stem().string();
    if (!ljspeech_labels(dir, n).empty()) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  hmm::UtteranceFiles files;
  for (const std::string& n : names) files.add(n, dir / "wav" / (n + ".wav"), ljspeech_labels(dir, n));
  return files;
}

}  // namespace

hmm::UtteranceFiles corpus_speech_files(const corpus::Corpus& corpus, const std::vector<std::string>& names) {
  hmm::UtteranceFiles files;
  files.silence_phones = corpus.silence_phones;
  for (const std::string& n : names) files.add(n, corpus.wav(n), corpus.lab(n));
  return files;
}

hmm::UtteranceFiles find_speech(const fs::path& dir, const std::string& list) {
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a folder");
  hmm::UtteranceFiles files;
  if (fs::exists(dir / "corpus.toml")) {
    if (list != "train" && list != "test")
      throw Error(dir.string() + ": unknown list \"" + list + "\"; expected train or test");
    const corpus::Corpus corpus = corpus::load_corpus(dir);
    files = corpus_speech_files(corpus, list == "train" ? corpus.train : corpus.test);
    if (files.names.empty()) throw Error((dir / (list + ".list")).string() + ": no utterances listed");
  } else if (fs::is_directory(dir / "wav") && (fs::is_directory(dir / "phones") || fs::is_directory(dir / "lab"))) {
    files = ljspeech_files(dir);
    if (files.names.empty()) throw Error(dir.string() + ": no wav/NAME.wav with a phones/NAME.txt or lab/NAME.lab");
  } else {
    throw Error(dir.string() + ": neither a corpus folder (corpus.toml) nor the LJ Speech layout (wav/ + phones/ or lab/)");
  }
  return files;
}

TranscribeReport transcribe_speech(const fs::path& dir, const fs::path& out, const words::Pronunciations& dictionary) {
  const fs::path audio = fs::is_directory(dir / "flac") ? dir / "flac" : dir / "wav";
  if (!fs::is_directory(audio) || !fs::is_directory(dir / "text"))
    throw Error(dir.string() + ": expected flac/ID.flac (or wav/ID.wav) beside text/ID.txt");
  std::vector<fs::path> recordings;
  for (const auto& e : fs::directory_iterator(audio))
    if (e.path().extension() == ".flac" || e.path().extension() == ".wav") recordings.push_back(e.path());
  std::sort(recordings.begin(), recordings.end());
  TranscribeReport report;
  fs::create_directories(out / "wav");
  fs::create_directories(out / "phones");
  for (const fs::path& r : recordings) {
    const std::string id = r.stem().string();
    const fs::path text = dir / "text" / (id + ".txt");
    if (!fs::exists(text)) {
      report.without_text.push_back(id);
      continue;
    }
    std::vector<std::string> phones;
    try {
      phones = phones_of_transcript(read_file(text, "the transcript", kMaxScriptFileBytes), dictionary, &report.spelled_by_espeak);
    } catch (const Error& e) {
      fail_in_file(text, e.what());
    }
    std::string line;
    for (const std::string& p : phones) line += (line.empty() ? "" : " ") + p;
    write_file_atomic(out / "phones" / (id + ".txt"), line + "\n");
    const fs::path link = out / "wav" / (id + ".wav");
    std::error_code ec;
    fs::remove(link, ec);
    fs::create_symlink(fs::absolute(r), link);
    ++report.utterances;
  }
  if (report.utterances == 0) throw Error(dir.string() + ": no recording with its transcript");
  return report;
}

std::vector<hmm::TrainingUtterance> load_speech(const corpus::Corpus& corpus, const std::vector<std::string>& names,
                                                int threads) {
  return hmm::load_utterances(corpus_speech_files(corpus, names), threads);
}

std::vector<corpus::RecordedUtterance> aligned_recordings(const fs::path& dir, const hmm::PhoneModel& model, int count,
                                                          int threads) {
  hmm::UtteranceFiles files = find_speech(dir);
  if (static_cast<int>(files.size()) > count) {
    files.names.resize(static_cast<size_t>(count));
    files.wavs.resize(static_cast<size_t>(count));
    files.labels.resize(static_cast<size_t>(count));
  }
  const PauseNames labelled = PauseNames::from_silence_phones(files.silence_phones), generated;
  // The model's pause names become the generated corpus's (its corpus.toml lists the
  // defaults); an aligner's "spoken noise" (spn: a laugh, a cough) moves the face like a pause.
  auto corpus_phone = [&](const std::string& name) {
    if (name == model.hmms.pauses.silence) return generated.silence;
    if (name == model.hmms.pauses.short_pause || name == "spn") return generated.short_pause;
    return name;
  };
  std::vector<corpus::RecordedUtterance> out(files.size());
  parallel_for(files.size(), threads, [&](std::size_t i) {
    std::vector<std::string> phones;
    for (const hmm::Label& l : hmm::read_labels(files.labels[i], labelled)) phones.push_back(hmm::fold_stress(l.name));
    const std::vector<float> speech = audio::read_speech(files.wavs[i]);
    hmm::DecodedPath path;
    try {
      path = hmm::force_align_path(model.hmms, audio::compute_features(speech), phones);
    } catch (const Error& e) {
      fail_in_file(files.labels[i], e.what());
    }
    corpus::RecordedUtterance& r = out[i];
    r.name = files.names[i];
    r.samples.reserve(speech.size());
    for (float x : speech) r.samples.push_back(static_cast<int16_t>(std::lround(std::clamp(x, -1.0f, 1.0f) * 32767.0f)));
    const int64_t total = static_cast<int64_t>(r.samples.size());
    // The same times `hmm align` writes: frames' window centres, phone starts moved by the
    // model's learnt offsets (hmm/boundary_offsets.h), so the face moves where a labeller
    // would have put the phones, as in a generated corpus.
    auto sample_at = [&](int64_t units) { return std::min<int64_t>(units * corpus::kCorpusSampleRate / 10'000'000, total); };
    for (const hmm::Label& l : hmm::path_labels(model.hmms, path, false, model.boundaries)) {
      const int64_t start = sample_at(l.start), end = sample_at(l.end);
      if (end > start) r.phones.push_back({corpus_phone(l.name), start, end});
    }
    if (r.phones.empty()) fail_in_file(files.wavs[i], "the alignment found no phones");
    r.phones.back().end = total;  // the last phone runs to the end of the audio
  });
  return out;
}

corpus::CorpusSummary make_corpus_from_audio(const corpus::CorpusMakeOptions& options, const fs::path& dir,
                                             const fs::path& model) {
  return corpus::make_corpus_from_recordings(
      options, dir.string(), aligned_recordings(dir, hmm::load_phone_model(model), options.train + options.test));
}

}  // namespace speechface::pipeline

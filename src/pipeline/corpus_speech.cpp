#include "pipeline/corpus_speech.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "pipeline/script.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

namespace {

hmm::UtteranceFiles ljspeech_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "wav")) {
    if (e.path().extension() != ".wav") continue;
    const std::string n = e.path().stem().string();
    if (fs::exists(dir / "phones" / (n + ".txt"))) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  hmm::UtteranceFiles files;
  for (const std::string& n : names) files.add(n, dir / "wav" / (n + ".wav"), dir / "phones" / (n + ".txt"));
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
  } else if (fs::is_directory(dir / "phones") && fs::is_directory(dir / "wav")) {
    files = ljspeech_files(dir);
    if (files.names.empty()) throw Error(dir.string() + ": no wav/NAME.wav with a phones/NAME.txt");
  } else {
    throw Error(dir.string() + ": neither a corpus folder (corpus.toml) nor the LJ Speech layout (wav/ + phones/)");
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

}  // namespace speechface::pipeline

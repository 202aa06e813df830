// Speech for the HMMs from folders, the one place that knows which files make one: a corpus
// folder through the one corpus reader (corpus::load_corpus), so HMM and face training see
// exactly the files `corpus check` checked, and the LJ Speech layout (wav/NAME.wav +
// phones/NAME.txt, phone sequences without times) as an adapter beside it.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "corpus/corpus.h"
#include "corpus/generate.h"
#include "hmm/phone_model.h"
#include "hmm/train.h"
#include "hmm/training_data.h"
#include "words/word_recognizer.h"

namespace speechface::pipeline {

// The wav and label files of `names` (from corpus.train or corpus.test).
hmm::UtteranceFiles corpus_speech_files(const corpus::Corpus& corpus, const std::vector<std::string>& names);

// `dir` is a corpus folder (corpus.toml; `list` = "train" or "test" picks its list) or the
// LJ Speech layout (every wav/NAME.wav with a phones/NAME.txt, sorted; no lists). Throws
// Error naming what is missing or malformed.
hmm::UtteranceFiles find_speech(const std::filesystem::path& dir, const std::string& list = "train");

// Read speech with transcripts but no phones (LibriSpeech's layout: flac/ID.flac or
// wav/ID.wav beside text/ID.txt) turned into the LJ Speech layout `hmm train` reads:
// OUT/wav/ID.wav, a link to the recording (libsndfile reads FLAC by its content), and
// OUT/phones/ID.txt, phones_of_transcript of its text. Utterances in sorted order; an
// utterance without its text is skipped and listed. Errors name the file.
struct TranscribeReport {
  int utterances = 0;
  std::vector<std::string> spelled_by_espeak;  // words the dictionary lacks
  std::vector<std::string> without_text;
};
TranscribeReport transcribe_speech(const std::filesystem::path& dir, const std::filesystem::path& out,
                                   const words::Pronunciations& dictionary);

// Real speech for `corpus make --audio-from`: the first `count` recordings of `dir` (a corpus
// folder or the LJ Speech layout, find_speech; wav/NAME.wav with phones/NAME.txt or
// lab/NAME.lab), each forced-aligned with `model`'s HMMs so the articulatory model moves with
// the phones as they were really spoken; pauses by the generated corpus's (default) names.
std::vector<corpus::RecordedUtterance> aligned_recordings(const std::filesystem::path& dir, const hmm::PhoneModel& model,
                                                          int count, int threads = 0);
// `corpus make --audio-from DIR --hmm MODEL`: the corpus of DIR's first options.train +
// options.test recordings, aligned with the HMMs of the folder MODEL.
corpus::CorpusSummary make_corpus_from_audio(const corpus::CorpusMakeOptions& options, const std::filesystem::path& dir,
                                             const std::filesystem::path& model);

// `names` from corpus.train or corpus.test; on `threads` threads. Errors name the file.
std::vector<hmm::TrainingUtterance> load_speech(const corpus::Corpus& corpus, const std::vector<std::string>& names,
                                                int threads = 0);

}  // namespace speechface::pipeline

// Speaker-independent word recognition for English (issue 34): CMU PocketSphinx with
// Debian's en-us acoustic model, language model and dictionary decodes the words of a
// recording, each with its time and the pronunciation it chose. Our own HMMs then align
// those phones (pipeline/), as they do a script: a voice the phone HMMs never heard still
// gets the phones a large vocabulary and a language model make likely, which is what
// Rhubarb Lip Sync does and what a phone loop alone cannot (docs/benchmarks.md).
//
// The recording is cut at pauses (frames 30 dB below the loudest stretch's level for
// 0.3 s or more) into chunks decoded in parallel, one decoder per thread.
#pragma once
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace speechface::words {

// The model folder: en-us/ (acoustic), en-us.lm.bin (language model), cmudict-en-us.dict.
// SPEECHFACE_POCKETSPHINX_MODEL overrides Debian's /usr/share/pocketsphinx/model/en-us.
std::filesystem::path default_model_dir();

struct WordRecognizerOptions {
  std::filesystem::path model_dir = default_model_dir();
  int threads = 0;              // decoders run at once; 0: all cores
  double min_pause_s = 0.3;     // a chunk ends at a pause this long
  double max_chunk_s = 30.0;    // ... or, without one, at the quietest frame before this
  // Words whose posterior (PocketSphinx's, from its lattice) is below this are left out:
  // noise and music decode to confident-looking words otherwise.
  double min_word_posterior = 0.0;
};

struct RecognizedWord {
  std::string word;          // lower case, as the dictionary spells it ("don't")
  std::vector<std::string> phones;  // the pronunciation the decoder chose, ARPAbet, no stress
  double start_s = 0, end_s = 0;    // from the recording's start
  double posterior = 1;             // 0..1
};

struct Pronunciations {
  std::map<std::string, std::vector<std::string>> entries;  // "word" and "word(2)" -> phones
};
// Reads a CMU dictionary ("word(2) P H O N E S" lines). Throws Error naming the file.
Pronunciations read_dictionary(const std::filesystem::path& path);

class WordRecognizer {
 public:
  // Checks that the model folder holds its three parts; throws Error naming what is missing
  // or damaged (a decoder that will not start).
  explicit WordRecognizer(WordRecognizerOptions options = {});
  ~WordRecognizer();
  WordRecognizer(const WordRecognizer&) = delete;
  WordRecognizer& operator=(const WordRecognizer&) = delete;

  // The words of 16 kHz mono samples in [-1, 1], in time order. Silence gives none.
  std::vector<RecognizedWord> recognize(std::span<const float> samples) const;

  const Pronunciations& dictionary() const { return dictionary_; }
  const WordRecognizerOptions& options() const { return options_; }

 private:
  WordRecognizerOptions options_;
  Pronunciations dictionary_;
};

// Where the recording may be cut: [first, last) sample ranges that hold sound, split at
// pauses of options.min_pause_s and at most options.max_chunk_s long. Exposed for tests.
struct Chunk {
  std::size_t first = 0, last = 0;
};
std::vector<Chunk> speech_chunks(std::span<const float> samples, const WordRecognizerOptions& options);

}  // namespace speechface::words

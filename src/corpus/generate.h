// `speechface corpus make`: a speech + 3-D marker corpus generated from espeak-ng speech
// and the articulatory model, written in the corpus folder format of
// ../shared/design/ARCHITECTURE.md (docs/corpus-model.md describes what it contains).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "corpus/articulation.h"
#include "corpus/espeak_speech.h"
#include "corpus/generate_phones.h"
#include "markers/markers.h"
#include "corpus/wordlists.h"

namespace speechface::corpus {

// One synthetic speaker: espeak voice (variant, pitch, rate) and face, drawn from a seed.
struct SyntheticSpeaker {
  EspeakVoice voice;
  SpeakerFace face;
};
SyntheticSpeaker make_synthetic_speaker(Language language, uint64_t seed);

constexpr int kCorpusSampleRate = 16000;

struct GeneratedUtterance {
  std::vector<int16_t> samples;    // mono, kCorpusSampleRate
  std::vector<TimedPhone> phones;  // sample ranges at kCorpusSampleRate; "sil" first and last,
                                   // the last ending at samples.size()
  markers::MarkerData markers;              // face + head markers, 100 Hz
};

// How variable the generated speaker is (docs/corpus-model.md, "Token-to-token variation").
struct SpeechVariation {
  TokenVariation tokens;  // articulation, per utterance and per phone token
  double rate_sd = 0;     // per utterance: espeak-ng's speaking rate x N(1, sd)
};
// "none" (every token of a word the same: earlier corpora, byte for byte) or "speech".
SpeechVariation speech_variation(const std::string& name);

// Speaks `text` and moves the face with it. The leading silence (0.45-0.55 s, closed
// mouth) and trailing silence are the generator's; `utterance_seed` draws their length,
// the dither, the head motion and the marker noise.
GeneratedUtterance generate_utterance(Language language, const std::string& text,
                                      const SyntheticSpeaker& speaker, uint64_t utterance_seed,
                                      const SpeechVariation& variation = {},
                                      CoarticulationModel model = CoarticulationModel::cohen_massaro);

// Mono 16-bit PCM WAV, written atomically (Error naming the file when it cannot be).
void write_wav(const std::filesystem::path& path, const std::vector<int16_t>& samples, int rate);

// HTK label text: "start end phone" a line, times in 100 ns units.
std::string htk_labels(const std::vector<TimedPhone>& phones, int sample_rate);

struct CorpusMakeOptions {
  Language language = Language::english;
  std::filesystem::path out;
  int train = 216;
  int test = 100;
  uint64_t seed = 1;
  bool sentences = false;  // speak the sentence list instead of the word list
  bool force = false;      // write into a folder that is not empty
  std::string variation = "none";  // speech_variation()
  int repeats = 1;         // tokens of every training prompt (each its own utterance)
  CoarticulationModel model = CoarticulationModel::cohen_massaro;
};

struct CorpusSummary {
  int train = 0;
  int test = 0;
  double audio_seconds = 0;
};

// Writes the corpus: `train` and `test` prompts, evenly spaced through the lists (all of
// them at full size); wav/, lab/, markers/ per utterance, then train.list, test.list and
// corpus.toml last (a folder without corpus.toml is an unfinished corpus). Every file is
// written atomically. Throws Error when the lists are too short for the counts asked
// for, or `out` is a non-empty folder and `force` is off.
CorpusSummary make_corpus(const CorpusMakeOptions& options);

// Real speech meets modelled motion (`corpus make --audio-from`): recorded utterances,
// with phone times from a forced alignment, drive the same articulatory model. The first
// options.train utterances form train.list, the next options.test test.list.
struct RecordedUtterance {
  std::string name;
  std::vector<int16_t> samples;    // mono, kCorpusSampleRate
  std::vector<TimedPhone> phones;  // contiguous sample ranges covering `samples`
};
CorpusSummary make_corpus_from_recordings(const CorpusMakeOptions& options, const std::string& source,
                                          const std::vector<RecordedUtterance>& recordings);

}  // namespace speechface::corpus

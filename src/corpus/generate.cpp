#include "corpus/generate.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/phones.h"
#include "corpus/generate_random.h"

namespace speechface::corpus {

namespace fs = std::filesystem;

namespace {

// espeak-ng's adult variants (the novelty voices are left out).
constexpr std::array<const char*, 11> kVariants = {"m1", "m2", "m3", "m4", "m5", "m6", "m7",
                                                   "f1", "f2", "f3", "f4"};

std::vector<float> resample(const std::vector<int16_t>& in, int from_rate, int to_rate) {
  std::vector<float> source(in.size());
  src_short_to_float_array(in.data(), source.data(), static_cast<int>(in.size()));
  const double ratio = static_cast<double>(to_rate) / from_rate;
  std::vector<float> out(static_cast<size_t>(std::ceil(static_cast<double>(in.size()) * ratio)) + 64);
  SRC_DATA data{};
  data.data_in = source.data();
  data.input_frames = static_cast<long>(source.size());
  data.data_out = out.data();
  data.output_frames = static_cast<long>(out.size());
  data.src_ratio = ratio;
  const int err = src_simple(&data, SRC_SINC_MEDIUM_QUALITY, 1);
  if (err != 0) throw Error(std::string("libsamplerate failed: ") + src_strerror(err));
  out.resize(static_cast<size_t>(data.output_frames_gen));
  return out;
}

int64_t to_corpus_rate(int64_t espeak_sample, int espeak_rate) {
  return static_cast<int64_t>(std::llround(static_cast<double>(espeak_sample) * kCorpusSampleRate / espeak_rate));
}


std::string toml_string_array(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", \"" : "\"") + items[i] + "\"";
  return out + "]";
}

}  // namespace

SyntheticSpeaker make_synthetic_speaker(Language language, uint64_t seed) {
  detail::Rng rng(seed, 0x5bea4e);
  SyntheticSpeaker s;
  s.voice.name = espeak_voice_name(language) + "+" +
                 kVariants[static_cast<size_t>(rng.uniform_int(0, static_cast<int>(kVariants.size()) - 1))];
  s.voice.rate_wpm = rng.uniform_int(145, 185);
  s.voice.pitch = rng.uniform_int(30, 70);
  s.voice.pitch_range = rng.uniform_int(35, 70);
  s.face = make_speaker_face(seed);
  return s;
}

SpeechVariation speech_variation(const std::string& name) {
  SpeechVariation v;
  if (name == "none") return v;
  if (name != "speech") throw Error("unknown variation '" + name + "' (expected none or speech)");
  // Magnitudes and their sources: docs/corpus-model.md.
  v.rate_sd = 0.08;
  v.tokens.effort_sd = 0.10;
  v.tokens.jaw_sd = 0.06;
  v.tokens.lip_gap_sd_mm = 1.0;
  v.tokens.shape_sd = 0.06;
  v.tokens.timing_sd_s = 0.010;
  return v;
}

GeneratedUtterance generate_utterance(Language language, const std::string& text,
                                      const SyntheticSpeaker& speaker_in, uint64_t utterance_seed,
                                      const SpeechVariation& variation, CoarticulationModel model) {
  SyntheticSpeaker speaker = speaker_in;
  if (variation.rate_sd > 0) {
    detail::Rng rate(utterance_seed, 0x4a7e);
    const double factor = std::clamp(1.0 + variation.rate_sd * rate.normal(), 0.7, 1.3);
    speaker.voice.rate_wpm = std::clamp(static_cast<int>(std::lround(speaker.voice.rate_wpm * factor)), 80, 450);
  }
  const EspeakUtterance speech = synthesize_with_espeak(text, speaker.voice);
  const std::vector<TimedPhone> spoken = phones_from_espeak(language, speech.phonemes, text);
  detail::Rng rng(utterance_seed, 0xa0d10);

  // Silence of our own around espeak's speech: the closed-mouth frames of the leading
  // silence are the base face of the method.
  const auto lead = static_cast<int64_t>(std::llround(rng.uniform(0.45, 0.55) * kCorpusSampleRate));
  const auto trail = static_cast<int64_t>(std::llround(rng.uniform(0.20, 0.30) * kCorpusSampleRate));
  const std::vector<float> voiced = resample(speech.samples, speech.sample_rate, kCorpusSampleRate);

  GeneratedUtterance out;
  const int64_t total = lead + static_cast<int64_t>(voiced.size()) + trail;
  std::vector<float> signal(static_cast<size_t>(total), 0.0f);
  std::copy(voiced.begin(), voiced.end(), signal.begin() + lead);
  // Dither (sigma 2 LSB): a recording is never digital zero, and a zero silence would
  // give the front end log(0) power.
  for (float& v : signal) v += static_cast<float>(rng.normal() * 2.0 / 32768.0);
  out.samples.resize(signal.size());
  src_float_to_short_array(signal.data(), out.samples.data(), static_cast<int>(signal.size()));

  out.phones.push_back({PauseNames{}.silence, 0, 0});
  for (const TimedPhone& p : spoken) {
    const int64_t start = lead + to_corpus_rate(p.start, speech.sample_rate);
    const int64_t end = std::min(lead + to_corpus_rate(p.end, speech.sample_rate), total);
    if (end <= start) continue;
    if (out.phones.size() == 1) out.phones.front().end = start;
    out.phones.push_back({p.phone, start, end});
  }
  if (out.phones.size() < 2) throw Error("espeak-ng gave no usable phones for \"" + text + "\"");
  out.phones.push_back({PauseNames{}.silence, out.phones.back().end, total});

  AnimationOptions animation;
  animation.variation = variation.tokens;
  animation.model = model;
  out.markers = animate_face(language, out.phones, kCorpusSampleRate, total, speaker.face, utterance_seed, animation);
  return out;
}

void write_wav(const fs::path& path, const std::vector<int16_t>& samples, int rate) {
  AtomicFile file(path);
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* sf = sf_open(file.temp_path().c_str(), SFM_WRITE, &info);
  if (sf == nullptr) fail_in_file(path, std::string("cannot write WAV: ") + sf_strerror(nullptr));
  const sf_count_t written = sf_write_short(sf, samples.data(), static_cast<sf_count_t>(samples.size()));
  const int close_err = sf_close(sf);
  if (written != static_cast<sf_count_t>(samples.size()) || close_err != 0)
    fail_in_file(path, "writing the WAV samples failed (disk full?)");
  file.commit();
}

std::string htk_labels(const std::vector<TimedPhone>& phones, int sample_rate) {
  std::string out;
  for (const TimedPhone& p : phones) {
    // 100 ns units; exact for 16 kHz (625 per sample).
    const auto start = static_cast<long long>(p.start * 10'000'000LL / sample_rate);
    const auto end = static_cast<long long>(p.end * 10'000'000LL / sample_rate);
    out += std::to_string(start) + " " + std::to_string(end) + " " + p.phone + "\n";
  }
  return out;
}

namespace {

void check_output_folder(const CorpusMakeOptions& options) {
  std::error_code ec;
  if (fs::exists(options.out) && !fs::is_directory(options.out))
    fail_in_file(options.out, "exists and is not a folder");
  if (fs::is_directory(options.out) && !fs::is_empty(options.out, ec) && !options.force)
    fail_in_file(options.out, "folder is not empty (use --force to write into it)");
}

// wav/, lab/ and markers/ of one utterance; returns its audio length in seconds.
double write_utterance(const fs::path& out, const std::string& name, const std::vector<int16_t>& samples,
                       const std::vector<TimedPhone>& phones, const markers::MarkerData& markers) {
  write_wav(out / "wav" / (name + ".wav"), samples, kCorpusSampleRate);
  write_file_atomic(out / "lab" / (name + ".lab"), htk_labels(phones, kCorpusSampleRate));
  markers::write_trc(out / "markers" / (name + ".trc"), markers);
  return static_cast<double>(samples.size()) / kCorpusSampleRate;
}

// The lists, then corpus.toml last: a folder without corpus.toml is an unfinished corpus.
void write_corpus_files(const CorpusMakeOptions& options, const std::string& train_list, const std::string& test_list,
                        const std::string& comment, const std::string& name) {
  write_file_atomic(options.out / "train.list", train_list);
  write_file_atomic(options.out / "test.list", test_list);
  const std::string lang = language_code(options.language);
  std::ostringstream toml;
  toml << "# " << comment << "\n"
       << "name = \"" << name << "\"\n"
       << "language = \"" << lang << "\"\n"
       << "units = \"mm\"\n"
       << "face_markers = " << toml_string_array(face_marker_names()) << "\n"
       << "head_markers = " << toml_string_array(head_marker_names()) << "\n"
       << "silence_phones = " << toml_string_array(default_silence_phones()) << "\n"
       << "# The closed-mouth base face: the frames inside the leading silence of every\n"
       << "# training utterance.\n"
       << "base_face = \"leading-silence\"\n";
  write_file_atomic(options.out / "corpus.toml", toml.str());
}

}  // namespace

CorpusSummary make_corpus(const CorpusMakeOptions& options) {
  const PromptList& prompts =
      options.sentences ? sentence_prompts(options.language) : word_prompts(options.language);
  const std::string what = options.sentences ? "sentences" : "words";
  if (options.train < 0 || options.test < 0) throw Error("--train and --test must not be negative");
  if (static_cast<size_t>(options.train) > prompts.train.size())
    throw Error("--train " + std::to_string(options.train) + ": the " + language_code(options.language) +
                " training list has only " + std::to_string(prompts.train.size()) + " " + what);
  if (static_cast<size_t>(options.test) > prompts.test.size())
    throw Error("--test " + std::to_string(options.test) + ": the " + language_code(options.language) +
                " test list has only " + std::to_string(prompts.test.size()) + " " + what);
  check_output_folder(options);

  const SyntheticSpeaker speaker = make_synthetic_speaker(options.language, options.seed);
  const SpeechVariation variation = speech_variation(options.variation);
  if (options.repeats < 1 || options.repeats > 20) throw Error("--repeat must be in [1, 20]");
  CorpusSummary summary;
  std::string train_list, test_list;
  auto make_set = [&](const std::vector<Prompt>& set, int count, const char* prefix, uint64_t stream,
                      std::string& list) {
    for (int i = 0; i < count; ++i) {
      // Evenly spaced through the list: the lists are grouped by phone, so a small
      // corpus still samples all the groups.
      const size_t index = static_cast<size_t>(i) * set.size() / static_cast<size_t>(count);
      const Prompt& prompt = set[index];
      char number[16];
      std::snprintf(number, sizeof number, "%03d", i + 1);
      const std::string name = std::string(prefix) + number + "_" + prompt.name;
      // Training prompts may be said several times (test prompts once): each token its own
      // utterance, "_2", "_3", ... after the first, so one-token corpora keep their names.
      const int tokens = stream == 1 ? options.repeats : 1;
      for (int r = 0; r < tokens; ++r) {
        const std::string token = r == 0 ? name : name + "_" + std::to_string(r + 1);
        const uint64_t key = stream * 100'000 + static_cast<uint64_t>(i) + 1'000'000ull * static_cast<uint64_t>(r);
        const uint64_t utterance_seed = detail::Rng(options.seed, key).next();
        const GeneratedUtterance utt = generate_utterance(options.language, prompt.text, speaker, utterance_seed, variation, options.model);
        summary.audio_seconds += write_utterance(options.out, token, utt.samples, utt.phones, utt.markers);
        list += token + "\n";
      }
    }
  };
  make_set(prompts.train, options.train, "tr", 1, train_list);
  make_set(prompts.test, options.test, "te", 2, test_list);
  summary.train = options.train * options.repeats;
  summary.test = options.test;
  std::ostringstream comment;
  comment << "Generated by `speechface corpus make` (docs/corpus-model.md): espeak-ng voice " << speaker.voice.name
          << ", rate " << speaker.voice.rate_wpm << " wpm, pitch " << speaker.voice.pitch << ", range "
          << speaker.voice.pitch_range << "; seed " << options.seed << "; " << what
          << (options.variation == "none" ? "" : "; variation " + options.variation)
          << (options.model == CoarticulationModel::cohen_massaro ? "" : "; coarticulation " + model_name(options.model))
          << (options.repeats > 1 ? "; " + std::to_string(options.repeats) + " tokens per training prompt" : "") << ".";
  write_corpus_files(options, train_list, test_list, comment.str(),
                     "generated-" + language_code(options.language) + "-seed" + std::to_string(options.seed) +
                         (options.sentences ? "-sentences" : "") +
                         (options.model == CoarticulationModel::cohen_massaro ? "" : "-" + model_name(options.model)));
  return summary;
}

CorpusSummary make_corpus_from_recordings(const CorpusMakeOptions& options, const std::string& source,
                                          const std::vector<RecordedUtterance>& recordings) {
  if (options.train < 0 || options.test < 0 ||
      static_cast<size_t>(options.train) + static_cast<size_t>(options.test) > recordings.size())
    throw Error("--audio-from: " + std::to_string(recordings.size()) + " recordings, but --train " +
                std::to_string(options.train) + " + --test " + std::to_string(options.test) + " asked for");
  check_output_folder(options);
  const SpeakerFace face = make_speaker_face(options.seed);
  CorpusSummary summary;
  std::string train_list, test_list;
  for (size_t i = 0; i < static_cast<size_t>(options.train + options.test); ++i) {
    const RecordedUtterance& r = recordings[i];
    const uint64_t motion_seed = detail::Rng(options.seed, 300'000 + static_cast<uint64_t>(i)).next();
    markers::MarkerData markers;
    try {
      AnimationOptions animation;
      animation.model = options.model;
      markers = animate_face(options.language, r.phones, kCorpusSampleRate, static_cast<int64_t>(r.samples.size()),
                             face, motion_seed, animation);
    } catch (const Error& e) {
      throw Error(source + ": " + r.name + ": " + e.what());
    }
    summary.audio_seconds += write_utterance(options.out, r.name, r.samples, r.phones, markers);
    (i < static_cast<size_t>(options.train) ? train_list : test_list) += r.name + "\n";
  }
  summary.train = options.train;
  summary.test = options.test;
  write_corpus_files(options, train_list, test_list,
                     "Made by `speechface corpus make --audio-from` (docs/corpus-model.md): recorded speech from " +
                         source + ", phone times from a forced alignment, face seed " + std::to_string(options.seed) +
                         ".",
                     "recorded-" + language_code(options.language) + "-seed" + std::to_string(options.seed));
  return summary;
}

}  // namespace speechface::corpus

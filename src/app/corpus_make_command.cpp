// `speechface corpus make`: generates a speech + 3-D marker corpus (docs/corpus-model.md).
#include <chrono>
#include <cstdio>
#include <memory>

#include <algorithm>
#include <cmath>

#include "app/commands.h"
#include "core/parallel.h"
#include "hmm/phone_model.h"
#include "audio/audio.h"
#include "audio/features.h"
#include "core/error.h"
#include "corpus/generate.h"
#include "hmm/labels.h"

namespace speechface::app {

namespace {
struct CorpusMakeArgs {
  std::string language;
  std::filesystem::path out;
  int train = 216;
  int test = 100;
  uint64_t seed = 1;
  bool sentences = false;
  bool force = false;
  std::string variation = "none";
  std::string model = "cohen-massaro";
  int repeats = 1;
  std::filesystem::path audio_from, hmm;
};

namespace fs = std::filesystem;

// Real speech for --audio-from: DIR/wav/NAME.wav with DIR/phones/NAME.txt (or
// DIR/lab/NAME.lab), in name order; each forced-aligned with the phone HMMs so the
// articulatory model moves with the phones as they were really spoken.
std::vector<corpus::RecordedUtterance> recordings(const fs::path& dir, const fs::path& hmm_dir, int count) {
  const hmm::PhoneModel model = hmm::load_phone_model(hmm_dir);
  std::vector<fs::path> wavs;
  if (!fs::is_directory(dir / "wav")) fail_in_file(dir, "--audio-from expects a folder with wav/ and phones/ (or lab/)");
  for (const auto& e : fs::directory_iterator(dir / "wav"))
    if (e.path().extension() == ".wav") wavs.push_back(e.path());
  std::sort(wavs.begin(), wavs.end());
  if (static_cast<int>(wavs.size()) > count) wavs.resize(static_cast<size_t>(count));
  std::vector<corpus::RecordedUtterance> out(wavs.size());
  parallel_for(wavs.size(), 0, [&](std::size_t i) {
    const std::string name = wavs[i].stem().string();
    fs::path labels = dir / "phones" / (name + ".txt");
    if (!fs::exists(labels)) labels = dir / "lab" / (name + ".lab");
    if (!fs::exists(labels)) fail_in_file(wavs[i], "no phones/" + name + ".txt or lab/" + name + ".lab beside it");
    std::vector<std::string> phones;
    for (const hmm::Label& l : hmm::read_labels(labels)) phones.push_back(hmm::fold_stress(l.name));
    const std::vector<float> speech = audio::read_speech(wavs[i]);
    const hmm::DecodedPath path = hmm::force_align_path(model.hmms, audio::compute_features(speech), phones);
    corpus::RecordedUtterance& r = out[i];
    r.name = name;
    r.samples.reserve(speech.size());
    for (float x : speech) r.samples.push_back(static_cast<int16_t>(std::lround(std::clamp(x, -1.0f, 1.0f) * 32767.0f)));
    const int64_t total = static_cast<int64_t>(r.samples.size());
    // The same times `hmm align` writes: frames' window centres, phone starts moved by the
    // model's learnt offsets (hmm/boundary_offsets.h), so the face moves where a labeller
    // would have put the phones, as in a generated corpus.
    auto sample_at = [&](int64_t units) {
      return std::min<int64_t>(units * corpus::kCorpusSampleRate / 10'000'000, total);
    };
    for (const hmm::Label& l : hmm::path_labels(model.hmms, path, false, model.boundaries)) {
      const int64_t start = sample_at(l.start), end = sample_at(l.end);
      // Aligners' "spoken noise" (spn: a laugh, a cough) moves the face like a pause.
      const std::string phone = l.name == "spn" ? "sp" : l.name;
      if (end > start) r.phones.push_back({phone, start, end});
    }
    if (r.phones.empty()) fail_in_file(wavs[i], "the alignment found no phones");
    r.phones.back().end = total;  // the last phone runs to the end of the audio
  });
  return out;
}
}  // namespace

void add_corpus_make_command(CLI::App& corpus) {
  auto args = std::make_shared<CorpusMakeArgs>();
  CLI::App* cmd = corpus.add_subcommand(
      "make", "Generate a corpus: espeak-ng speech, HTK phone labels and 3-D face markers from an articulatory model");
  cmd->add_option("--lang", args->language, "Language: en or ja")->required()->check(CLI::IsMember({"en", "ja"}));
  cmd->add_option("--out", args->out, "Corpus folder to create")->required();
  cmd->add_option("--train", args->train, "Training (\"closed\") utterances")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--test", args->test, "Test (\"open\") utterances")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--seed", args->seed, "Speaker (voice, pitch, rate, face) and motion seed")->capture_default_str();
  cmd->add_flag("--sentences", args->sentences, "Speak the sentence list instead of the word list");
  cmd->add_flag("--force", args->force, "Write into a folder that is not empty");
  cmd->add_option("--variation", args->variation,
                  "none: every token of a word alike; speech: token-to-token variation of rate, effort, targets and "
                  "timing (docs/corpus-model.md)")
      ->check(CLI::IsMember({"none", "speech"}))
      ->capture_default_str();
  cmd->add_option("--model", args->model,
                  "Coarticulation model moving the markers: cohen-massaro (dominance functions) or ohman (vowel-to-vowel "
                  "carrier + superposed consonants + second-order dynamics; docs/corpus-model.md)")
      ->check(CLI::IsMember({"cohen-massaro", "ohman"}))
      ->capture_default_str();
  cmd->add_option("--repeat", args->repeats, "Tokens of every training prompt")->check(CLI::Range(1, 20))->capture_default_str();
  cmd->add_option("--audio-from", args->audio_from,
                  "Recorded speech instead of espeak-ng: DIR/wav/*.wav + DIR/phones/*.txt (e.g. ../shared/data/ljspeech)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--hmm", args->hmm, "Phone HMMs (a model folder) that align --audio-from's speech");
  cmd->callback([args] {
    corpus::CorpusMakeOptions options;
    options.language = corpus::parse_language(args->language);
    options.out = args->out;
    options.train = args->train;
    options.test = args->test;
    options.seed = args->seed;
    options.sentences = args->sentences;
    options.force = args->force;
    options.variation = args->variation;
    options.repeats = args->repeats;
    options.model = corpus::coarticulation_model(args->model);
    const auto t0 = std::chrono::steady_clock::now();
    corpus::CorpusSummary s;
    if (!args->audio_from.empty()) {
      if (args->hmm.empty()) throw Error("--audio-from needs --hmm MODEL to align the recordings");
      s = corpus::make_corpus_from_recordings(options, args->audio_from.string(),
                                              recordings(args->audio_from, args->hmm, options.train + options.test));
    } else {
      s = corpus::make_corpus(options);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %d training + %d test utterances, %.1f s of speech, made in %.1f s\n",
                options.out.c_str(), s.train, s.test, s.audio_seconds, seconds);
  });
}

}  // namespace speechface::app

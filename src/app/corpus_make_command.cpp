// `speechface corpus make`: generates a speech + 3-D marker corpus (docs/corpus-model.md).
#include <chrono>
#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "core/error.h"
#include "corpus/generate.h"
#include "pipeline/corpus_speech.h"

namespace speechface::app {

void add_corpus_make_command(CLI::App& corpus) {
  // The generator's options are bound directly (their defaults are the command's); language
  // and model are named on the command line and parsed when it runs.
  struct CorpusMakeArgs {
    corpus::CorpusMakeOptions options;
    std::string language;
    std::string model = corpus::model_name(corpus::CorpusMakeOptions{}.model);
    std::filesystem::path audio_from, hmm;
  };
  auto args = std::make_shared<CorpusMakeArgs>();
  CLI::App* cmd = corpus.add_subcommand(
      "make", "Generate a corpus: espeak-ng speech, HTK phone labels and 3-D face markers from an articulatory model");
  cmd->add_option("--lang", args->language, "Language: en or ja")->required()->check(CLI::IsMember({"en", "ja"}));
  cmd->add_option("--out", args->options.out, "Corpus folder to create")->required();
  cmd->add_option("--train", args->options.train, "Training (\"closed\") utterances")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--test", args->options.test, "Test (\"open\") utterances")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--seed", args->options.seed, "Speaker (voice, pitch, rate, face) and motion seed")->capture_default_str();
  cmd->add_flag("--sentences", args->options.sentences, "Speak the sentence list instead of the word list");
  cmd->add_flag("--force", args->options.force, "Write into a folder that is not empty");
  cmd->add_option("--variation", args->options.variation,
                  "none: every token of a word alike; speech: token-to-token variation of rate, effort, targets and "
                  "timing (docs/corpus-model.md)")
      ->check(CLI::IsMember({"none", "speech"}))->capture_default_str();
  cmd->add_option("--model", args->model,
                  "Coarticulation model moving the markers: cohen-massaro (dominance functions) or ohman (vowel-to-vowel "
                  "carrier + superposed consonants + second-order dynamics; docs/corpus-model.md)")
      ->check(CLI::IsMember({"cohen-massaro", "ohman"}))->capture_default_str();
  cmd->add_option("--repeat", args->options.repeats, "Tokens of every training prompt")->check(CLI::Range(1, 20))->capture_default_str();
  cmd->add_option("--audio-from", args->audio_from,
                  "Recorded speech instead of espeak-ng: DIR/wav/*.wav + DIR/phones/*.txt (e.g. ../shared/data/ljspeech)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--hmm", args->hmm, "Phone HMMs (a model folder) that align --audio-from's speech");
  cmd->callback([args] {
    corpus::CorpusMakeOptions options = args->options;
    options.language = corpus::parse_language(args->language);
    options.model = corpus::coarticulation_model(args->model);
    if (!args->audio_from.empty() && args->hmm.empty()) throw Error("--audio-from needs --hmm MODEL to align the recordings");
    const auto t0 = std::chrono::steady_clock::now();
    const corpus::CorpusSummary s = args->audio_from.empty()
                                        ? corpus::make_corpus(options)
                                        : pipeline::make_corpus_from_audio(options, args->audio_from, args->hmm);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %d training + %d test utterances, %.1f s of speech, made in %.1f s\n",
                options.out.c_str(), s.train, s.test, s.audio_seconds, seconds);
  });
}

}  // namespace speechface::app

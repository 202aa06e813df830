// `speechface corpus check DIR`: validates a corpus folder before training on it.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/error.h"
#include "corpus/corpus.h"
#include "corpus/corpus_check.h"
#include "pipeline/corpus_speech.h"
#include "words/word_recognizer.h"

namespace speechface::app {

void add_corpus_command(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("corpus", "Audiovisual corpus folders (corpus.toml, wav/, lab/, markers/)");
  cmd->require_subcommand(1);
  struct TranscribeArgs {
    std::filesystem::path dir, out, dictionary = words::default_model_dir() / "cmudict-en-us.dict";
  };
  auto t = std::make_shared<TranscribeArgs>();
  CLI::App* transcribe = cmd->add_subcommand(
      "transcribe", "Read speech with transcripts (flac/ or wav/ + text/ID.txt, LibriSpeech's layout) -> wav/ + phones/ "
                    "for `hmm train --data` (the dictionary's pronunciations, espeak-ng for words it lacks)");
  transcribe->add_option("dir", t->dir, "Folder with flac/ID.flac (or wav/ID.wav) and text/ID.txt")->required();
  transcribe->add_option("--out", t->out, "Folder to write wav/ (links) and phones/ into")->required();
  transcribe->add_option("--dictionary", t->dictionary, "CMU pronouncing dictionary")->capture_default_str();
  transcribe->callback([t] {
    const pipeline::TranscribeReport r = pipeline::transcribe_speech(t->dir, t->out, words::read_dictionary(t->dictionary));
    std::printf("%s: %d utterances transcribed into phones; %zu words spelled by espeak-ng (not in %s)%s\n",
                t->out.c_str(), r.utterances, r.spelled_by_espeak.size(), t->dictionary.filename().c_str(),
                r.without_text.empty() ? "" : (", " + std::to_string(r.without_text.size()) + " recordings without text skipped").c_str());
  });
  struct CheckArgs {
    std::filesystem::path dir;
    std::string format = "text";
    corpus::CheckOptions check;
  };
  auto opts = std::make_shared<CheckArgs>();
  CLI::App* check = cmd->add_subcommand(
      "check", "Check a corpus: counts, rates, audio/label/marker durations, unknown phones, gaps; exits 1 on errors");
  check->add_option("dir", opts->dir, "Corpus folder")->required();
  check->add_option("--format", opts->format, "Output format")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  check->add_option("--max-gap", opts->check.max_gap_seconds, "Longest marker gap (s) that is interpolated, not warned about")
      ->check(CLI::PositiveNumber)->capture_default_str();
  check->callback([opts] {
    const corpus::CheckReport report = corpus::check_corpus(corpus::load_corpus(opts->dir), opts->check);
    if (opts->format == "json")
      std::printf("%s\n", report.to_json().dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    else std::printf("%s", report.to_text().c_str());
    std::fflush(stdout);
    if (!report.ok())
      throw Error(opts->dir.string() + ": corpus check found " + std::to_string(report.errors.size()) + " errors");
  });
}

}  // namespace speechface::app

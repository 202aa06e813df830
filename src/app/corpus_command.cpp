// `speechface corpus check DIR`: validates a corpus folder before training on it.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/error.h"
#include "corpus/corpus.h"
#include "corpus/corpus_check.h"

namespace speechface::app {

namespace {
struct CorpusCheckOptions {
  std::filesystem::path dir;
  std::string format = "text";
  corpus::CheckOptions check;
};
}  // namespace

void add_corpus_command(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("corpus", "Audiovisual corpus folders (corpus.toml, wav/, lab/, markers/)");
  cmd->require_subcommand(1);
  auto opts = std::make_shared<CorpusCheckOptions>();
  CLI::App* check = cmd->add_subcommand(
      "check", "Check a corpus: counts, rates, audio/label/marker durations, unknown phones, gaps; exits 1 on errors");
  check->add_option("dir", opts->dir, "Corpus folder")->required();
  check->add_option("--format", opts->format, "Output format")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  check->add_option("--max-gap", opts->check.max_gap_seconds, "Longest marker gap (s) that is interpolated, not warned about")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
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

// `speechface hmm score`: HResults-style %Corr / %Acc of recognised phones against
// references, stress folded and silences ignored on both sides (hmm/score.h).
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "hmm/score.h"

namespace speechface::app {

void add_hmm_score_command(CLI::App& hmm) {
  struct ScoreArgs {
    std::filesystem::path ref, hyp;
    std::string format = "text";
  };
  auto opts = std::make_shared<ScoreArgs>();
  CLI::App* cmd = hmm.add_subcommand("score", "Phone %Corr and %Acc of hypotheses against references (HResults-style)");
  cmd->add_option("--ref", opts->ref, "Folder of reference labels (.lab, .txt phone sequences, .TextGrid)")->required();
  cmd->add_option("--hyp", opts->hyp, "Folder of hypothesis labels, matched to the references by file name")->required();
  cmd->add_option("--format", opts->format, "Output: text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  cmd->callback([opts] {
    const hmm::FolderScore score = hmm::score_folders(opts->ref, opts->hyp);
    const hmm::ScoreResult& r = score.total;
    if (opts->format == "json") {
      std::printf("%s\n", r.to_json().dump(2).c_str());
    } else {
      std::printf("%d files, %d reference phones\n", score.files, r.n);
      std::printf("PHONE: %%Corr=%.2f, Acc=%.2f [H=%d, D=%d, S=%d, I=%d, N=%d]\n", r.percent_correct(), r.accuracy(),
                  r.correct, r.deletions, r.substitutions, r.insertions, r.n);
    }
  });
}

}  // namespace speechface::app

// `speechface farm slurm SCENE` and `speechface farm status OUT`: option parsing and printing
// around farm/scene_plan.h (the plan, the scripts, the submission, the frame scan).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "core/error.h"
#include "farm/scene_plan.h"

namespace speechface::app {

namespace {

struct SlurmArgs {
  farm::SlurmOptions options;
  bool dry_run = false;
};

struct StatusArgs {
  std::filesystem::path out, scene;
  std::string frames;
};

void slurm(SlurmArgs& a) {
  a.options.prepared = [](const scene::Scene& scene, const production::PreparedScene& p) {
    if (p.animated) std::fprintf(stderr, "farm: animated %s once for every chunk\n", scene.animation.audio.c_str());
    print_script_warning(scene, p);
    if (p.solved_shapes) std::fprintf(stderr, "farm: solved the character's shapes once for every chunk\n");
  };
  const farm::SlurmPlan plan = farm::plan_slurm(a.options);
  const farm::FarmJob& job = plan.job;
  if (job.chunks.empty()) {
    std::printf("%s: all %d frames present and readable; nothing to submit\n", job.out.c_str(), job.last - job.first + 1);
    return;
  }
  std::printf("%s: %zu frames to render in %zu chunks (frames %d-%d; %zu present)\n", job.out.c_str(), plan.todo.size(),
              job.chunks.size(), job.first, job.last, plan.status.present.size());
  std::printf("scripts: %s, %s; Open Job Description: %s\n", plan.render_script().c_str(), plan.final_script().c_str(),
              plan.openjd().c_str());
  if (a.dry_run) return;
  const farm::SlurmIds ids = farm::submit_slurm(plan);
  std::printf("submitted: array job %s, final job %s\n", ids.array.c_str(), ids.final.c_str());
}

void status(const StatusArgs& a) {
  const farm::ExpectedFrames e = farm::expected_frames(a.out, a.scene, a.frames);
  const farm::FrameStatus s = farm::scan_frames(a.out, e.pattern, e.frames.first, e.frames.last);
  std::printf("%s: frames %d-%d: %zu present, %zu missing, %zu unreadable\n", a.out.c_str(), e.frames.first,
              e.frames.last, s.present.size(), s.missing.size(), s.unreadable.size());
  std::printf("missing: %s\nunreadable: %s\n", farm::runs_text(s.missing).c_str(), farm::runs_text(s.unreadable).c_str());
  if (!s.complete()) throw Error("farm status: frames are missing or unreadable in " + a.out.string());
}

}  // namespace

void add_farm_command(CLI::App& root) {
  CLI::App* farm_cmd = root.add_subcommand("farm", "Render farms: Slurm job arrays, Open Job Description, frame status");
  farm_cmd->require_subcommand(1);
  auto s = std::make_shared<SlurmArgs>();
  CLI::App* slurm_cmd = farm_cmd->add_subcommand("slurm", "Split a scene's render into a Slurm job array and submit it");
  slurm_cmd->add_option("SCENE", s->options.scene, "Scene file")->required()->check(CLI::ExistingFile);
  slurm_cmd->add_option("--out", s->options.out, "Output folder shared by the nodes (default: the scene's)");
  slurm_cmd->add_option("--chunk", s->options.chunk, "Frames per task")->check(CLI::Range(1, 1000000))->capture_default_str();
  slurm_cmd->add_option("--partition", s->options.partition, "Slurm partition (default: the cluster's)");
  slurm_cmd->add_flag("--dry-run", s->dry_run, "Write the scripts, submit nothing");
  slurm_cmd->callback([s] { slurm(*s); });
  auto t = std::make_shared<StatusArgs>();
  CLI::App* status_cmd = farm_cmd->add_subcommand("status", "Which frames exist, which are missing or unreadable");
  status_cmd->add_option("OUT", t->out, "Output folder")->required();
  status_cmd->add_option("--scene", t->scene, "The scene (gives the frame range and file pattern; default: the plan farm slurm left in OUT/farm)");
  status_cmd->add_option("--frames", t->frames, "Frame range A-B instead of the scene's");
  status_cmd->callback([t] { status(*t); });
}

}  // namespace speechface::app

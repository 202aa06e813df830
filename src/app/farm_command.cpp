// `speechface farm slurm SCENE` and `speechface farm status OUT`: option parsing and printing
// around farm/farm.h (the plan, the scripts, the frame scan).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/face_pipeline.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/subprocess.h"
#include "farm/farm.h"
#include "scene/animation.h"
#include "scene/scene_file.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

struct SlurmArgs {
  fs::path scene, out;
  int chunk = 25;
  std::string partition;
  bool dry_run = false;
};

struct StatusArgs {
  fs::path out, scene;
  std::string frames;
};

fs::path this_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("speechface") : self;
}

std::string ranges_text(const std::vector<int>& frames) {
  std::string s;
  for (const farm::FrameRange& r : farm::chunk_frames(frames, 1 << 30))
    s += (s.empty() ? "" : ", ") + (r.first == r.last ? std::to_string(r.first) : farm::to_string(r));
  return s.empty() ? "none" : s;
}

// The scene's frames: synthesising the animation once (audio-driven scenes) into OUT.
farm::FrameRange frames_of(scene::Scene& scene, const fs::path& out) {
  if (animate_scene_audio(scene, out, true))
    std::fprintf(stderr, "farm: animated %s once for every chunk\n", scene.animation.audio.c_str());
  if (solve_scene_shapes(scene, out, true))
    std::fprintf(stderr, "farm: solved the character's shapes once for every chunk\n");
  const double seconds = scene.animation.file.empty() ? 0.0 : scene::read_animation(scene.animation.file).duration();
  return farm::scene_frames(scene, seconds);
}

void slurm(const SlurmArgs& a) {
  scene::Scene scene = load_render_scene(a.scene);
  const fs::path out = fs::absolute(a.out.empty() ? scene.output.folder : a.out).lexically_normal();
  // What goes into the scripts is checked before anything is made, the folder included.
  farm::check_script_text(out.string(), "the output folder");
  farm::check_script_text(fs::absolute(a.scene).string(), "the scene's path");
  if (!a.partition.empty()) farm::check_slurm_name(a.partition, "--partition", true);
  fs::create_directories(out);
  const farm::FrameRange all = frames_of(scene, out);
  farm::split_frames(all.first, all.last, a.chunk);  // too many chunks: refused before the frames are scanned
  // Re-running renders only what is missing; an unreadable frame is removed first, so the
  // chunk's --resume renders it again.
  const farm::FrameStatus status = farm::scan_frames(out, scene.output.pattern, all.first, all.last);
  for (const int f : status.unreadable) fs::remove(out / scene::frame_file_name(scene.output.pattern, f));
  std::vector<int> todo = status.missing;
  todo.insert(todo.end(), status.unreadable.begin(), status.unreadable.end());
  std::sort(todo.begin(), todo.end());

  farm::FarmJob job;
  job.executable = this_executable();
  job.scene = fs::absolute(a.scene).lexically_normal();
  job.out = out;
  job.first = all.first;
  job.last = all.last;
  job.partition = a.partition;
  job.fps = scene.output.fps;
  job.chunks = farm::chunk_frames(todo, a.chunk);
  job.ffmpeg_pattern = scene.output.pattern == "frame_{:04d}.exr" ? "frame_%04d.exr" : "";
  const fs::path dir = out / "farm";
  // Every script is made (and so every value in it checked) before anything is written.
  const std::string openjd = farm::openjd_template(job, a.chunk);
  const std::string render_script = job.chunks.empty() ? "" : farm::sbatch_array_script(job);
  const std::string final_script = job.chunks.empty() ? "" : farm::sbatch_final_script(job, scene.animation.audio);
  fs::create_directories(out / farm::kLogFolder);  // Slurm does not create the folder of --output
  write_file_atomic(dir / "job.openjd.yaml", openjd);
  write_file_atomic(dir / farm::kPlanFile, farm::plan_json(scene.output.pattern, all));
  if (job.chunks.empty()) {
    std::printf("%s: all %d frames present and readable; nothing to submit\n", out.c_str(), all.last - all.first + 1);
    return;
  }
  write_file_atomic(dir / "render.sbatch", render_script);
  write_file_atomic(dir / "final.sbatch", final_script);
  std::printf("%s: %zu frames to render in %zu chunks (frames %d-%d; %zu present)\n", out.c_str(), todo.size(),
              job.chunks.size(), all.first, all.last, status.present.size());
  std::printf("scripts: %s, %s; Open Job Description: %s\n", (dir / "render.sbatch").c_str(),
              (dir / "final.sbatch").c_str(), (dir / "job.openjd.yaml").c_str());
  if (a.dry_run) return;
  std::string id;
  // --chdir: the jobs run in OUT, where the scripts' relative log paths point.
  const std::string chdir = "--chdir=" + out.string();
  if (run_program_output({"sbatch", "--parsable", chdir, (dir / "render.sbatch").string()}, &id) != 0)
    throw Error("sbatch refused " + (dir / "render.sbatch").string() + " (see its message above)");
  id = id.substr(0, id.find_first_of(";\n"));
  std::string final_id;
  // --kill-on-invalid-dep: when a chunk fails for good, the final job is dropped instead of
  // waiting forever; re-running `farm slurm` submits a new one.
  if (run_program_output({"sbatch", "--parsable", chdir, "--dependency=afterok:" + id, "--kill-on-invalid-dep=yes",
                          (dir / "final.sbatch").string()},
                         &final_id) != 0)
    throw Error("sbatch refused " + (dir / "final.sbatch").string());
  std::printf("submitted: array job %s, final job %s\n", id.c_str(), final_id.substr(0, final_id.find('\n')).c_str());
}

int status(const StatusArgs& a) {
  int first = 0, last = -1;
  std::string pattern = "frame_{:04d}.exr";
  if (!a.scene.empty()) {
    scene::Scene scene = load_render_scene(a.scene);
    pattern = scene.output.pattern;
    const fs::path anim = a.out / "animation.json";
    if (!scene.animation.audio.empty() && fs::exists(anim)) scene.animation.file = anim;
    const double seconds = scene.animation.file.empty() ? 0.0 : scene::read_animation(scene.animation.file).duration();
    const farm::FrameRange r = farm::scene_frames(scene, seconds);
    first = r.first, last = r.last;
  } else if (a.frames.empty()) {
    // `farm slurm` left its plan in OUT/farm: which frames, under which names.
    const fs::path plan = a.out / "farm" / farm::kPlanFile;
    if (!fs::exists(plan))
      throw Error("farm status: " + plan.string() + " is missing (was OUT rendered by `farm slurm`?); give --scene SCENE or "
                  "--frames A-B to say which frames should exist");
    const farm::Plan p = farm::read_plan(plan);
    pattern = p.pattern;
    first = p.frames.first, last = p.frames.last;
  }
  if (!a.frames.empty()) {
    const scene::FrameRange r = scene::parse_frame_range(a.frames);
    first = r.first, last = r.last;
  }
  const farm::FrameStatus s = farm::scan_frames(a.out, pattern, first, last);
  std::printf("%s: frames %d-%d: %zu present, %zu missing, %zu unreadable\n", a.out.c_str(), first, last,
              s.present.size(), s.missing.size(), s.unreadable.size());
  std::printf("missing: %s\nunreadable: %s\n", ranges_text(s.missing).c_str(), ranges_text(s.unreadable).c_str());
  return s.complete() ? 0 : 1;
}

}  // namespace

void add_farm_command(CLI::App& root) {
  CLI::App* farm_cmd = root.add_subcommand("farm", "Render farms: Slurm job arrays, Open Job Description, frame status");
  farm_cmd->require_subcommand(1);
  auto s = std::make_shared<SlurmArgs>();
  CLI::App* slurm_cmd = farm_cmd->add_subcommand("slurm", "Split a scene's render into a Slurm job array and submit it");
  slurm_cmd->add_option("SCENE", s->scene, "Scene file")->required()->check(CLI::ExistingFile);
  slurm_cmd->add_option("--out", s->out, "Output folder shared by the nodes (default: the scene's)");
  slurm_cmd->add_option("--chunk", s->chunk, "Frames per task")->check(CLI::Range(1, 1000000))->capture_default_str();
  slurm_cmd->add_option("--partition", s->partition, "Slurm partition (default: the cluster's)");
  slurm_cmd->add_flag("--dry-run", s->dry_run, "Write the scripts, submit nothing");
  slurm_cmd->callback([s] { slurm(*s); });
  auto t = std::make_shared<StatusArgs>();
  CLI::App* status_cmd = farm_cmd->add_subcommand("status", "Which frames exist, which are missing or unreadable");
  status_cmd->add_option("OUT", t->out, "Output folder")->required();
  status_cmd->add_option("--scene", t->scene, "The scene (gives the frame range and file pattern; default: the plan farm slurm left in OUT/farm)");
  status_cmd->add_option("--frames", t->frames, "Frame range A-B instead of the scene's");
  status_cmd->callback([t] {
    if (status(*t) != 0) throw Error("farm status: frames are missing or unreadable in " + t->out.string());
  });
}

}  // namespace speechface::app

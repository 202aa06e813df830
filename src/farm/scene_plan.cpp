#include "farm/scene_plan.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/subprocess.h"
#include "scene/animation.h"
#include "scene/scene_file.h"

namespace speechface::farm {
namespace fs = std::filesystem;

namespace {

fs::path this_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("speechface") : self;
}

double animation_seconds(const scene::Scene& scene) {
  return scene.animation.file.empty() ? 0.0 : scene::read_animation(scene.animation.file).duration();
}

}  // namespace

SlurmPlan plan_slurm(const SlurmOptions& o) {
  scene::Scene scene = production::load_render_scene(o.scene);
  const fs::path out = fs::absolute(o.out.empty() ? scene.output.folder : o.out).lexically_normal();
  // What goes into the scripts is checked before anything is made, the folder included.
  check_script_text(out.string(), "the output folder");
  check_script_text(fs::absolute(o.scene).string(), "the scene's path");
  if (!o.partition.empty()) check_slurm_name(o.partition, "--partition", true);
  fs::create_directories(out);
  // The animation is synthesised once, for every chunk.
  const production::PreparedScene prepared = production::prepare_scene(scene, out, true);
  if (o.prepared) o.prepared(scene, prepared);
  const FrameRange all = scene_frames(scene, animation_seconds(scene));
  split_frames(all.first, all.last, o.chunk);  // too many chunks: refused before the frames are scanned

  SlurmPlan plan;
  plan.status = scan_frames(out, scene.output.pattern, all.first, all.last);
  for (const int f : plan.status.unreadable) fs::remove(out / scene::frame_file_name(scene.output.pattern, f));
  plan.todo = plan.status.missing;
  plan.todo.insert(plan.todo.end(), plan.status.unreadable.begin(), plan.status.unreadable.end());
  std::sort(plan.todo.begin(), plan.todo.end());

  FarmJob& job = plan.job;
  job.executable = o.executable.empty() ? this_executable() : o.executable;
  job.scene = fs::absolute(o.scene).lexically_normal();
  job.out = out;
  job.first = all.first;
  job.last = all.last;
  job.partition = o.partition;
  job.fps = scene.output.fps;
  job.chunks = chunk_frames(plan.todo, o.chunk);
  job.ffmpeg_pattern = scene.output.pattern == "frame_{:04d}.exr" ? "frame_%04d.exr" : "";
  plan.folder = out / "farm";
  // Every script is made (and so every value in it checked) before anything is written.
  const std::string openjd = openjd_template(job, o.chunk);
  const std::string render_script = job.chunks.empty() ? "" : sbatch_array_script(job);
  const std::string final_script = job.chunks.empty() ? "" : sbatch_final_script(job, scene.animation.audio);
  fs::create_directories(out / kLogFolder);  // Slurm does not create the folder of --output
  write_file_atomic(plan.openjd(), openjd);
  write_file_atomic(plan.folder / kPlanFile, plan_json(scene.output.pattern, all));
  if (job.chunks.empty()) return plan;
  write_file_atomic(plan.render_script(), render_script);
  write_file_atomic(plan.final_script(), final_script);
  return plan;
}

SlurmIds submit_slurm(const SlurmPlan& plan) {
  SlurmIds ids;
  // --chdir: the jobs run in OUT, where the scripts' relative log paths point.
  const std::string chdir = "--chdir=" + plan.job.out.string();
  if (run_program_output({"sbatch", "--parsable", chdir, plan.render_script().string()}, &ids.array) != 0)
    throw Error("sbatch refused " + plan.render_script().string() + " (see its message above)");
  ids.array = ids.array.substr(0, ids.array.find_first_of(";\n"));
  // --kill-on-invalid-dep: when a chunk fails for good, the final job is dropped instead of
  // waiting forever; re-running `farm slurm` submits a new one.
  if (run_program_output({"sbatch", "--parsable", chdir, "--dependency=afterok:" + ids.array, "--kill-on-invalid-dep=yes",
                          plan.final_script().string()},
                         &ids.final) != 0)
    throw Error("sbatch refused " + plan.final_script().string());
  ids.final = ids.final.substr(0, ids.final.find('\n'));
  return ids;
}

ExpectedFrames expected_frames(const fs::path& out, const fs::path& scene_file, const std::string& frames) {
  ExpectedFrames e;
  if (!scene_file.empty()) {
    scene::Scene scene = production::load_render_scene(scene_file);
    e.pattern = scene.output.pattern;
    const fs::path anim = out / "animation.json";
    if (!scene.animation.audio.empty() && fs::exists(anim)) scene.animation.file = anim;
    e.frames = scene_frames(scene, animation_seconds(scene));
  } else if (frames.empty()) {
    // `farm slurm` left its plan in OUT/farm: which frames, under which names.
    const fs::path plan = out / "farm" / kPlanFile;
    if (!fs::exists(plan))
      throw Error("farm status: " + plan.string() + " is missing (was OUT rendered by `farm slurm`?); give --scene SCENE or "
                  "--frames A-B to say which frames should exist");
    const Plan p = read_plan(plan);
    e.pattern = p.pattern;
    e.frames = p.frames;
  }
  if (!frames.empty()) e.frames = scene::parse_frame_range(frames);
  return e;
}

std::string runs_text(const std::vector<int>& frames) {
  std::string s;
  for (const FrameRange& r : chunk_frames(frames, 1 << 30))
    s += (s.empty() ? "" : ", ") + (r.first == r.last ? std::to_string(r.first) : to_string(r));
  return s.empty() ? "none" : s;
}

}  // namespace speechface::farm

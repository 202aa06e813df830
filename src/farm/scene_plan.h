// A scene's render on a farm, from the scene file: `farm slurm` and `farm status` as library
// calls. Planning prepares the scene once into the shared output folder (production/: its
// animation, its character's shapes), so every chunk reuses the same files; a re-run plans
// only the frames that are missing or unreadable, and removes the unreadable ones first so
// that the chunk's --resume renders them again.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "farm/farm.h"
#include "production/scene_job.h"

namespace speechface::farm {

struct SlurmOptions {
  std::filesystem::path scene;
  std::filesystem::path out;         // empty: the scene's [output] folder
  int chunk = 25;                    // frames per task
  std::string partition;             // empty: the cluster's default
  std::filesystem::path executable;  // speechface on the nodes; empty: this process's own
  // Called once the scene is prepared (what was made now, for the caller to say).
  production::PreparedCallback prepared;
};

// What plan_slurm wrote into OUT/farm: render.sbatch and final.sbatch (only when there are
// chunks), job.openjd.yaml and plan.json (always).
struct SlurmPlan {
  FarmJob job;          // absolute paths; job.chunks empty: every frame present and readable
  FrameStatus status;   // before the unreadable frames were removed
  std::vector<int> todo;  // the frames the chunks render (missing and unreadable)
  std::filesystem::path folder;  // OUT/farm
  std::filesystem::path render_script() const { return folder / "render.sbatch"; }
  std::filesystem::path final_script() const { return folder / "final.sbatch"; }
  std::filesystem::path openjd() const { return folder / "job.openjd.yaml"; }
};

// Loads and checks the scene, checks every value that goes into the scripts before anything
// is made, prepares the scene into OUT, scans the frames and writes the scripts. Throws Error.
SlurmPlan plan_slurm(const SlurmOptions& options);

// sbatch of the array job, then of the final job after it (afterok, dropped when a chunk
// fails for good); both with --chdir=OUT. Throws Error when sbatch refuses.
struct SlurmIds {
  std::string array, final;
};
SlurmIds submit_slurm(const SlurmPlan& plan);

// The frames OUT should hold and their names: the scene's (for an audio-driven scene the
// length of the animation `farm slurm` made in OUT); without a scene, the plan `farm slurm`
// left in OUT/farm unless `frames` is given; `frames` ("A-B" or "N") sets the range.
struct ExpectedFrames {
  std::string pattern = "frame_{:04d}.exr";
  FrameRange frames{0, -1};
};
ExpectedFrames expected_frames(const std::filesystem::path& out, const std::filesystem::path& scene,
                               const std::string& frames);

// Sorted frames as runs for people: "0-3, 7, 9-10"; "none" when empty.
std::string runs_text(const std::vector<int>& frames);

}  // namespace speechface::farm

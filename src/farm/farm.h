// Render farms (issue 17): a long render split into chunks of frames, each chunk one
// scheduler task running `speechface render SCENE --frames A-B --resume`. The animation is
// synthesised once into the output folder before submission, so no chunk re-decodes the
// audio and every chunk sees the same bytes; frames are written atomically, so any node's
// frame is complete or absent, and --resume makes a requeued chunk start at its first
// missing frame. The Slurm job array and the Open Job Description template come from the
// same plan.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace speechface::farm {

using FrameRange = scene::FrameRange;

// A job array holds at most this many tasks (Slurm's MaxArraySize is often lower: 1001 by
// default; `sbatch` says so when it is).
inline constexpr int kMaxChunks = 10000;
// Slurm's logs, relative to the output folder (the jobs' working folder).
inline constexpr const char* kLogFolder = "farm-logs";

// [first, last] in chunks of at most `chunk` frames. Throws Error for chunk < 1 or more than
// kMaxChunks chunks.
std::vector<FrameRange> split_frames(int first, int last, int chunk);
// Only the given frames (sorted), as contiguous runs split at most `chunk` long.
std::vector<FrameRange> chunk_frames(const std::vector<int>& frames, int chunk);
std::string to_string(const FrameRange& r);  // "A-B" (what --frames takes)

struct FarmJob {
  std::filesystem::path executable;  // absolute path of speechface on the nodes
  std::filesystem::path scene;       // absolute
  std::filesystem::path out;         // absolute output folder (shared by all nodes)
  std::vector<FrameRange> chunks;
  int first = 0, last = 0;           // the whole range, for the final check
  std::string partition;             // empty: the cluster's default
  std::string name = "speechface";
  double fps = 25;
  std::string ffmpeg_pattern = "frame_%04d.exr";  // the frames for ffmpeg; empty: no previews
};

// Scripts are data, never code (issue 35): every value written into one is checked first.
// A path may hold anything but control characters and "{{" (it is quoted for bash and
// YAML); partition and job names only Slurm's own characters. Throw Error naming `what`.
void check_script_text(const std::string& value, const std::string& what);
void check_slurm_name(const std::string& value, const std::string& what, bool list);
// `value` with control characters written as \xNN, for messages.
std::string printable(const std::string& value);

// The job array: task i renders chunks[i]; --requeue so a chunk whose node dies runs again
// (and resumes at its first missing frame). Logs in OUT/farm-logs/: the scripts expect to be
// submitted with --chdir=OUT (`farm slurm` does).
std::string sbatch_array_script(const FarmJob& job);
// Runs after every chunk succeeded (--dependency=afterok): checks every frame and writes
// the preview (H.264 with the audio, when the scene has audio) and the contact sheet.
std::string sbatch_final_script(const FarmJob& job, const std::filesystem::path& audio);
// The same plan for Deadline-style managers: one step, a CHUNK[INT] task parameter with
// contiguous chunks of the same size.
std::string openjd_template(const FarmJob& job, int chunk);

// Which frames of [first, last] exist, and which are there but unreadable (truncated,
// not EXR): what `farm status` reports and what a re-run renders again.
struct FrameStatus {
  std::vector<int> present, missing, unreadable;
  bool complete() const { return missing.empty() && unreadable.empty(); }
};
FrameStatus scan_frames(const std::filesystem::path& out, const std::string& pattern, int first, int last);

// What `farm slurm` leaves in OUT/farm/plan.json so that `farm status OUT` alone knows which
// frames should exist and under which names.
inline constexpr const char* kPlanFile = "plan.json";
struct Plan {
  std::string pattern;
  FrameRange frames;
};
std::string plan_json(const std::string& pattern, const FrameRange& frames);
Plan read_plan(const std::filesystem::path& path);  // throws Error naming the file and key

// The frame range a scene renders (scene::last_frame, the rule render uses).
FrameRange scene_frames(const scene::Scene& scene, double animation_seconds);

}  // namespace speechface::farm

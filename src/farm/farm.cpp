#include "farm/farm.h"

#include <cctype>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file.h"
#include "core/text_fields.h"
#include "scene/scene_file.h"
#include "render/exr.h"

namespace speechface::farm {
namespace fs = std::filesystem;

namespace {
void check_chunk_count(std::size_t chunks, int chunk) {
  if (chunks > static_cast<std::size_t>(kMaxChunks))
    throw Error("farm: " + std::to_string(chunks) + " chunks of at most " + std::to_string(chunk) +
                " frames; a job array holds at most " + std::to_string(kMaxChunks) + " tasks: raise --chunk");
}
}  // namespace

std::vector<FrameRange> split_frames(int first, int last, int chunk) {
  if (chunk < 1) throw Error("--chunk must be at least 1 frame");
  check_chunk_count(last < first ? 0 : (static_cast<std::size_t>(last - first) / static_cast<std::size_t>(chunk)) + 1, chunk);
  std::vector<FrameRange> out;
  for (long a = first; a <= last; a += chunk)
    out.push_back({static_cast<int>(a), static_cast<int>(std::min<long>(last, a + chunk - 1))});
  return out;
}

std::vector<FrameRange> chunk_frames(const std::vector<int>& frames, int chunk) {
  if (chunk < 1) throw Error("--chunk must be at least 1 frame");
  std::vector<FrameRange> out;
  for (const int f : frames) {
    if (!out.empty() && out.back().last == f - 1 && out.back().last - out.back().first + 1 < chunk)
      out.back().last = f;
    else
      out.push_back({f, f});
    check_chunk_count(out.size(), chunk);
  }
  return out;
}

std::string to_string(const FrameRange& r) { return std::to_string(r.first) + "-" + std::to_string(r.last); }

void check_script_text(const std::string& value, const std::string& what) {
  if (text::has_control_character(value))
    throw Error("farm: " + what + " \"" + printable(value) +
                "\" holds a control character (a newline, tab or escape); a name that goes into a job script may not");
  // Open Job Description reads {{ ... }} in any string as a template expression.
  if (value.find("{{") != std::string::npos)
    throw Error("farm: " + what + " \"" + value + "\" holds \"{{\", which Open Job Description reads as a template expression");
}

void check_slurm_name(const std::string& value, const std::string& what, bool list) {
  if (value.empty() || value.size() > 64)
    throw Error("farm: " + what + " must be 1 to 64 characters, got " + std::to_string(value.size()));
  for (const char c : value)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || (list && c == ',')))
      throw Error("farm: " + what + " \"" + printable(value) + "\": expected letters, digits, '_', '-', '.'" +
                  (list ? std::string(" and ',' between names") : std::string()));
}

std::string printable(const std::string& value) {
  std::string out;
  for (const char c : value) {
    if (!text::is_control_character(c)) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
    }
  }
  return out;
}

namespace {

// Single-quoted for bash: the paths are the user's and may hold anything but control
// characters (check_job refused those), quotes, $() and backticks included.
std::string sh(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Single-quoted for YAML: a quote is doubled, nothing else is special inside.
std::string yaml(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// What goes into a script is checked once, before any of it is written.
void check_job(const FarmJob& job) {
  check_script_text(job.executable.string(), "the speechface executable's path");
  check_script_text(job.scene.string(), "the scene's path");
  check_script_text(job.out.string(), "the output folder");
  check_script_text(job.ffmpeg_pattern, "the frame pattern");
  check_slurm_name(job.name, "the job name", false);
  if (!job.partition.empty()) check_slurm_name(job.partition, "--partition", true);
  if (!(job.fps >= 1.0 && job.fps <= 1000.0)) throw Error("farm: fps " + std::to_string(job.fps) + " out of 1..1000");
}

// No user text in the #SBATCH lines but the checked names: the log folder is relative to
// the job's working folder, the output folder (`farm slurm` submits with --chdir=OUT), so a
// path never has to survive sbatch's own parsing of these lines, nor its %-patterns.
std::string header(const FarmJob& job, const std::string& name) {
  std::ostringstream s;
  s << "#!/usr/bin/env bash\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --output=" << kLogFolder << "/%x-%A_%a.log\n";
  if (!job.partition.empty()) s << "#SBATCH --partition=" << job.partition << "\n";
  return s.str();
}

}  // namespace

std::string sbatch_array_script(const FarmJob& job) {
  if (job.chunks.empty()) throw Error("farm: nothing to render");
  check_job(job);
  std::ostringstream s;
  s << header(job, job.name)
    << "#SBATCH --array=0-" << job.chunks.size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "# A chunk whose node fails is requeued and resumes at its first missing frame.\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --open-mode=append\n"
    << "# Written by `speechface farm slurm` (docs/farm.md). One task per chunk of frames.\n"
    << "set -euo pipefail\n"
    << "ranges=(";
  for (const FrameRange& r : job.chunks) s << ' ' << to_string(r);
  s << " )\n"
    << "range=${ranges[$SLURM_ARRAY_TASK_ID]}\n"
    << "# render exits 0 when every frame of the range exists, non-zero (and Slurm marks the\n"
    << "# task failed) otherwise; a frame is complete or absent, never half-written.\n"
    << "exec " << sh(job.executable.string()) << " render " << sh(job.scene.string()) << " --frames \"$range\" --resume --out "
    << sh(job.out.string()) << "\n";
  return s.str();
}

std::string sbatch_final_script(const FarmJob& job, const fs::path& audio) {
  check_job(job);
  check_script_text(audio.string(), "the scene's audio");
  std::ostringstream s;
  const std::string out = sh(job.out.string());
  s << header(job, job.name + "-final") << "#SBATCH --ntasks=1\n"
    << "# Runs once every chunk succeeded: every frame must be there and readable.\n"
    << "set -euo pipefail\n"
    << sh(job.executable.string()) << " farm status " << out << " --scene " << sh(job.scene.string()) << " --frames "
    << job.first << "-" << job.last << "\n"
    << "cd " << out << "\n";
  if (job.ffmpeg_pattern.empty()) {
    s << "# The scene's frame pattern is not one ffmpeg reads: no previews.\n";
    return s.str();
  }
  s << "ffmpeg -loglevel error -y -apply_trc iec61966_2_1 -framerate " << job.fps << " -start_number " << job.first
    << " -i " << sh(job.ffmpeg_pattern);
  if (!audio.empty()) s << " -i " << sh(audio.string()) << " -c:a aac -shortest";
  s << " -c:v libx264 -pix_fmt yuv420p -crf 18 preview.mp4\n"
    << "ffmpeg -loglevel error -y -apply_trc iec61966_2_1 -start_number " << job.first << " -i "
    << sh(job.ffmpeg_pattern) << " -vf \"select='not(mod(n\\,10))',scale=320:-2,format=rgb24,tile=5x"
    << std::max(1, (job.last - job.first + 1 + 49) / 50) << "\" -frames:v 1 contact_sheet.png\n";
  return s.str();
}

std::string openjd_template(const FarmJob& job, int chunk) {
  check_job(job);
  std::ostringstream s;
  s << "specificationVersion: 'jobtemplate-2023-09'\n"
    << "name: " << yaml(job.name) << "\n"
    << "steps:\n"
    << "- name: render\n"
    << "  parameterSpace:\n"
    << "    taskParameterDefinitions:\n"
    << "    - name: Frames\n"
    << "      type: CHUNK[INT]\n"
    << "      range: \"" << job.first << "-" << job.last << "\"\n"
    << "      chunks:\n"
    << "        defaultTaskCount: " << chunk << "\n"
    << "        rangeConstraint: CONTIGUOUS\n"
    << "  script:\n"
    << "    actions:\n"
    << "      onRun:\n"
    << "        command: " << yaml(job.executable.string()) << "\n"
    << "        args: ['render', " << yaml(job.scene.string()) << ", '--frames', '{{Task.Param.Frames}}', '--resume', "
    << "'--out', " << yaml(job.out.string()) << "]\n";
  return s.str();
}

FrameStatus scan_frames(const fs::path& out, const std::string& pattern, int first, int last) {
  FrameStatus st;
  for (int f = first; f <= last; ++f) {
    const fs::path p = out / scene::frame_file_name(pattern, f);
    if (!fs::exists(p)) {
      st.missing.push_back(f);
      continue;
    }
    (render::frame_is_complete(p) ? st.present : st.unreadable).push_back(f);
  }
  return st;
}

std::string plan_json(const std::string& pattern, const FrameRange& frames) {
  nlohmann::json j = {{"format", "speechface-farm-plan"}, {"version", 1}, {"pattern", pattern},
                      {"first_frame", frames.first}, {"last_frame", frames.last}};
  return j.dump(1) + "\n";
}

Plan read_plan(const fs::path& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(path, "the farm plan", 1 << 20));
  } catch (const nlohmann::json::exception& e) {
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "speechface-farm-plan")
    fail_in_file(path, "expected \"format\": \"speechface-farm-plan\" (written by `speechface farm slurm`)");
  Plan p;
  const auto whole = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long>() < 0 || j[key].get<long>() > scene::kMaxFrame)
      fail_in_file(path, std::string("\"") + key + "\": expected a frame number 0.." + std::to_string(scene::kMaxFrame));
    return static_cast<int>(j[key].get<long>());
  };
  p.frames = {whole("first_frame"), whole("last_frame")};
  if (p.frames.last < p.frames.first) fail_in_file(path, "\"last_frame\" is before \"first_frame\"");
  if (!j.contains("pattern") || !j["pattern"].is_string()) fail_in_file(path, "\"pattern\": expected a string");
  p.pattern = j["pattern"].get<std::string>();
  try {
    scene::check_frame_pattern(p.pattern);
  } catch (const Error& e) {
    fail_in_file(path, std::string("\"pattern\": ") + e.what());
  }
  return p;
}

FrameRange scene_frames(const scene::Scene& scene, double animation_seconds) {
  return {scene.output.first_frame, scene::last_frame(scene.output, animation_seconds)};
}

}  // namespace speechface::farm

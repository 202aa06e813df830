#include "farm/farm.h"

#include <sstream>

#include <OpenImageIO/imageio.h>

#include "core/error.h"

namespace speechface::farm {
namespace fs = std::filesystem;

std::vector<FrameRange> split_frames(int first, int last, int chunk) {
  if (chunk < 1) throw Error("--chunk must be at least 1 frame");
  std::vector<FrameRange> out;
  for (int a = first; a <= last; a += chunk) out.push_back({a, std::min(last, a + chunk - 1)});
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
  }
  return out;
}

std::string to_string(const FrameRange& r) { return std::to_string(r.first) + "-" + std::to_string(r.last); }

namespace {

// Single-quoted for bash: the paths are the user's and may hold anything.
std::string sh(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string header(const FarmJob& job, const std::string& name) {
  std::ostringstream s;
  s << "#!/usr/bin/env bash\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --output=" << (job.out / "farm-logs" / "%x-%A_%a.log").string() << "\n";
  if (!job.partition.empty()) s << "#SBATCH --partition=" << job.partition << "\n";
  return s.str();
}

}  // namespace

std::string sbatch_array_script(const FarmJob& job) {
  if (job.chunks.empty()) throw Error("farm: nothing to render");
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
  std::ostringstream s;
  s << "specificationVersion: 'jobtemplate-2023-09'\n"
    << "name: " << job.name << "\n"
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
    << "        command: '" << job.executable.string() << "'\n"
    << "        args: ['render', '" << job.scene.string() << "', '--frames', '{{Task.Param.Frames}}', '--resume', '--out', '"
    << job.out.string() << "']\n";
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
    // Readable = OpenEXR opens it and every scanline/tile decodes.
    bool ok = false;
    if (auto in = OIIO::ImageInput::open(p.string())) {
      std::vector<float> pixels(static_cast<std::size_t>(in->spec().image_pixels()) *
                                static_cast<std::size_t>(in->spec().nchannels));
      ok = in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
      in->close();
    }
    OIIO::geterror();  // clear
    (ok ? st.present : st.unreadable).push_back(f);
  }
  return st;
}

FrameRange scene_frames(const scene::Scene& scene, double animation_seconds) {
  return {scene.output.first_frame, scene::last_frame(scene.output, animation_seconds)};
}

}  // namespace speechface::farm

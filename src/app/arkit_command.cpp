// `speechface arkit ANIM --out OUT.csv|.json`: the ARKit weights of an animation, solved on
// the default head (arkit/); also what `animate --format arkit-*` writes.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "arkit/arkit_head.h"
#include "arkit/arkit_track.h"
#include "core/error.h"

namespace speechface::app {
namespace fs = std::filesystem;

void write_arkit_track(const fs::path& out, std::string format, const scene::Animation& anim, const fs::path& head_folder) {
  if (format.empty()) format = out.extension() == ".csv" ? "arkit-csv" : "arkit-json";
  if (format != "arkit-csv" && format != "arkit-json")
    throw Error(out.string() + ": unknown ARKit format '" + format + "' (expected arkit-csv or arkit-json)");
  const arkit::ArkitHead head = arkit::load_arkit_head(head_folder);
  if (anim.components != head.rig.components)
    throw Error("the animation has " + std::to_string(anim.components) + " face components but " +
                (head_folder / "rig").string() + " was built for " + std::to_string(head.rig.components) +
                " (`speechface rig build` with the animation's model)");
  const arkit::ArkitTrack track = arkit::solve_arkit(head, anim);
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  if (format == "arkit-csv")
    arkit::write_live_link_csv(out, track);
  else
    arkit::write_arkit_json(out, track);
  double marker = 0.0, lip = 0.0, worst = 0.0;
  for (const arkit::ArkitFrame& f : track.frames) {
    marker += f.marker_residual_mm, lip += f.lip_residual_mm;
    worst = std::max(worst, static_cast<double>(f.marker_residual_mm));
  }
  const double n = std::max<double>(1.0, static_cast<double>(track.frames.size()));
  std::printf("%s: %zu frames of ARKit weights at %g fps; fit to the method's face: markers %.2f mm mean (worst frame "
              "%.2f), lips %.2f mm; priors (cross-validated) l2 %g, l1 %g, symmetry %g, temporal %g\n",
              out.c_str(), track.frames.size(), track.fps, marker / n, worst, lip / n, track.priors.l2, track.priors.l1,
              track.priors.symmetry, track.priors.temporal);
}

void add_arkit_command(CLI::App& root) {
  struct Options {
    fs::path anim, out, head = "assets/head";
    std::string format;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand(
      "arkit", "ANIM -> ARKit's 52 blendshape weights (+ Oculus visemes) solved on the default head (docs/retarget.md)");
  cmd->add_option("ANIM", o->anim, "Animation file (JSON or CSV) of the head's face model")->required();
  cmd->add_option("--out", o->out, "Track to write: .csv (Live Link Face) or .json")->required();
  cmd->add_option("--format", o->format, "arkit-csv or arkit-json (default: from --out's extension)")
      ->check(CLI::IsMember({"arkit-csv", "arkit-json"}));
  cmd->add_option("--head", o->head, "Head folder with rig/, arkit.json and binding.toml")->capture_default_str();
  cmd->callback([o] { write_arkit_track(o->out, o->format, scene::read_animation(o->anim), o->head); });
}

}  // namespace speechface::app

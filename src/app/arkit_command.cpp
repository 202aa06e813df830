// `speechface arkit ANIM --out OUT.csv|.json`: the ARKit weights of an animation, solved on
// the default head (arkit/); also what `animate --format arkit-*` writes. `speechface
// retarget`: a user's character animated by them (retarget/). Option parsing and printing.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.h"
#include "arkit/arkit_track.h"
#include "character/character.h"
#include "core/error.h"
#include "core/text_fields.h"
#include "retarget/retarget.h"
#include "scene/animation.h"

namespace speechface::app {
namespace fs = std::filesystem;

void write_arkit_track(const fs::path& out, std::string format, const scene::Animation& anim, const fs::path& head_folder) {
  const arkit::ArkitTrack track = arkit::write_solved_track(out, std::move(format), anim, head_folder);
  const arkit::TrackFit fit = arkit::track_fit(track);
  std::printf("%s: %zu frames of ARKit weights at %g fps; fit to the method's face: markers %.2f mm mean (worst frame "
              "%.2f), lips %.2f mm; priors (cross-validated) l2 %g, l1 %g, symmetry %g, temporal %g\n",
              out.c_str(), track.frames.size(), track.fps, fit.marker_mean_mm, fit.marker_worst_mm, fit.lip_mean_mm,
              track.priors.l2, track.priors.l1, track.priors.symmetry, track.priors.temporal);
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

  struct RetargetOptions {
    fs::path rig, anim, out, names, head = "assets/head";
  };
  auto r = std::make_shared<RetargetOptions>();
  CLI::App* retarget = root.add_subcommand(
      "retarget", "Your character speaks: RIG (.glb/.gltf, or .fbx and more through assimp) + ANIM -> OUT.glb with its "
                  "morph targets animated by ARKit / Oculus name (docs/retarget.md)");
  retarget->add_option("--rig", r->rig, "The character: glTF/GLB, FBX, ... with ARKit or Oculus morph targets")->required();
  retarget->add_option("--anim", r->anim, "ANIM (face-model animation, solved on --head), a `speechface arkit` .json track or a Live Link Face .csv")
      ->required();
  retarget->add_option("--out", r->out, "The animated character (.glb)")->required();
  retarget->add_option("--names", r->names, "A JSON name map {\"rig name\": \"ARKit name\"} for other spellings");
  retarget->add_option("--head", r->head, "Head folder the animation is solved on")->capture_default_str();
  retarget->callback([r] {
    // Solved for the rig when it reads as a character (its lips bound the lip-parting shapes,
    // solve_arkit); one that does not is left to retarget_file, which says what is wrong with it.
    std::optional<character::Character> driven;
    try {
      driven = character::read_character(r->rig);
    } catch (const Error&) {
    }
    const arkit::ArkitTrack track = arkit::read_or_solve_track(r->anim, r->head, driven ? &driven->rig : nullptr);
    const retarget::RetargetReport report = retarget::retarget_file(r->rig, track, retarget::read_name_map(r->names), r->out);
    std::printf("%s: %d frames on %d mesh(es); %zu morph targets driven, %zu not (held at 0)\n", r->out.c_str(),
                report.frames, report.meshes, report.driven.size(), report.not_driven.size());
    if (!report.not_driven.empty())
      std::printf("%s: not ARKit or Oculus names: %s\n", r->out.c_str(), text::join(report.not_driven, ", ").c_str());
    if (!report.missing.empty())
      std::fprintf(stderr, "retarget: warning: %s has no %s, which the animation moves\n", r->rig.c_str(),
                   text::join(report.missing, ", ").c_str());
  });
}

}  // namespace speechface::app

// `speechface arkit ANIM --out OUT.csv|.json`: the ARKit weights of an animation, solved on
// the default head (arkit/); also what `animate --format arkit-*` writes.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "arkit/arkit_head.h"
#include "arkit/arkit_track.h"
#include "character/character.h"
#include "scene/animation.h"
#include "core/error.h"
#include "core/file.h"
#include "retarget/retarget.h"

namespace speechface::app {
namespace fs = std::filesystem;

namespace {

arkit::ArkitTrack solve_checked(const scene::Animation& anim, const fs::path& head_folder, arkit::ArkitHead* loaded = nullptr) {
  arkit::ArkitHead head = arkit::load_arkit_head(head_folder);
  if (anim.components != head.rig.components)
    throw Error("the animation has " + std::to_string(anim.components) + " face components but " +
                (head_folder / "rig").string() + " was built for " + std::to_string(head.rig.components) +
                " (`speechface rig build` with the animation's model)");
  arkit::ArkitTrack track = arkit::solve_arkit(head, anim);
  if (loaded) *loaded = std::move(head);
  return track;
}

// ANIM as an ARKit track: a track written by `speechface arkit` as it is, an animation of
// the face model solved on the head.
arkit::ArkitTrack track_of(const fs::path& anim, const fs::path& head_folder) {
  if (anim.extension() == ".json" && read_file(anim, "the animation", kMaxAnimationFileBytes).find("\"speechface-arkit\"") != std::string::npos)
    return arkit::read_arkit_json(anim);
  return solve_checked(scene::read_animation(anim), head_folder);
}

}  // namespace

bool solve_scene_shapes(scene::Scene& scene, const fs::path& folder, bool reuse) {
  if (!character::is_character_file(scene.head.rig)) return false;
  if (scene.animation.file.empty()) return false;  // a still gives its shapes itself (render says so)
  const fs::path cached = folder / "animation-shapes.json";
  if (reuse && fs::exists(cached)) {
    scene.animation.file = cached;
    return false;
  }
  scene::Animation anim = scene::read_animation(scene.animation.file);
  if (anim.has_shapes) return false;
  if (scene.head.arkit_head.empty())
    throw Error(scene.file.string() + ": [head] rig " + scene.head.rig.filename().string() +
                " is a character: name the head its ARKit shapes are solved on, e.g. arkit_head = \"../assets/head\"");
  const arkit::ArkitTrack track = solve_checked(anim, scene.head.arkit_head);
  fs::create_directories(folder);
  scene::write_animation_json(cached, arkit::with_shapes(std::move(anim), track));
  scene.animation.file = cached;
  return true;
}

void write_arkit_track(const fs::path& out, std::string format, const scene::Animation& anim, const fs::path& head_folder) {
  if (format.empty()) format = out.extension() == ".csv" ? "arkit-csv" : "arkit-json";
  if (format != "arkit-csv" && format != "arkit-json")
    throw Error(out.string() + ": unknown ARKit format '" + format + "' (expected arkit-csv or arkit-json)");
  const arkit::ArkitTrack track = solve_checked(anim, head_folder);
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

  struct RetargetOptions {
    fs::path rig, anim, out, names, head = "assets/head";
  };
  auto r = std::make_shared<RetargetOptions>();
  CLI::App* retarget = root.add_subcommand(
      "retarget", "Your character speaks: RIG (.glb/.gltf, or .fbx and more through assimp) + ANIM -> OUT.glb with its "
                  "morph targets animated by ARKit / Oculus name (docs/retarget.md)");
  retarget->add_option("--rig", r->rig, "The character: glTF/GLB, FBX, ... with ARKit or Oculus morph targets")->required();
  retarget->add_option("--anim", r->anim, "ANIM (face-model animation, solved on --head) or a `speechface arkit` .json track")
      ->required();
  retarget->add_option("--out", r->out, "The animated character (.glb)")->required();
  retarget->add_option("--names", r->names, "A JSON name map {\"rig name\": \"ARKit name\"} for other spellings");
  retarget->add_option("--head", r->head, "Head folder the animation is solved on")->capture_default_str();
  retarget->callback([r] {
    const arkit::ArkitTrack track = track_of(r->anim, r->head);
    const auto names = r->names.empty() ? std::map<std::string, std::string>{} : retarget::read_name_map(r->names);
    const retarget::RetargetReport report = retarget::retarget_file(r->rig, track, names, r->out);
    std::printf("%s: %d frames on %d mesh(es); %zu morph targets driven, %zu not (held at 0)\n", r->out.c_str(),
                report.frames, report.meshes, report.driven.size(), report.not_driven.size());
    auto list = [](const std::vector<std::string>& v) {
      std::string s;
      for (const std::string& n : v) s += (s.empty() ? "" : ", ") + n;
      return s;
    };
    if (!report.not_driven.empty()) std::printf("%s: not ARKit or Oculus names: %s\n", r->out.c_str(), list(report.not_driven).c_str());
    if (!report.missing.empty())
      std::fprintf(stderr, "retarget: warning: %s has no %s, which the animation moves\n", r->rig.c_str(),
                   list(report.missing).c_str());
  });
}

}  // namespace speechface::app

// Each subcommand of `speechface` registers itself on the root CLI11 app.
// A command's callback throws speechface::Error for anything the user must fix.
#pragma once
#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

#include "production/scene_job.h"
#include "scene/animation.h"

namespace speechface::app {

void add_doctor_command(CLI::App& root);
void add_render_command(CLI::App& root);
// "animate: warning: ANIM: ..." on stderr when an audio-driven scene's trusted script did
// not match its audio (render and farm slurm; src/app/render_command.cpp).
void print_script_warning(const scene::Scene& scene, const production::PreparedScene& prepared);
void add_head_command(CLI::App& root);
void add_markers_command(CLI::App& root);
void add_corpus_command(CLI::App& root);
// Registers `score` on the `hmm` subcommand.
void add_hmm_score_command(CLI::App& hmm);
void add_model_command(CLI::App& root);
void add_rig_command(CLI::App& root);
// Registers `train`, `adapt`, `align` and `recognize` on the `hmm` subcommand.
void add_hmm_commands(CLI::App& hmm);
// `face train` and `face eval` (src/app/face_command.cpp).
void add_face_command(CLI::App& root);
// `animate WAV --model MODEL --out ANIM` (src/app/animate_command.cpp).
void add_animate_command(CLI::App& root);
// `arkit ANIM --out TRACK` (src/app/arkit_command.cpp), and the writer `animate --format
// arkit-csv|arkit-json` shares: arkit::write_solved_track, then its fit printed.
void add_arkit_command(CLI::App& root);
void write_arkit_track(const std::filesystem::path& out, std::string format, const scene::Animation& anim,
                       const std::filesystem::path& head_folder);
// `export gltf` (src/app/export_command.cpp).
void add_export_command(CLI::App& root);
// `farm slurm` and `farm status` (src/app/farm_command.cpp).
void add_farm_command(CLI::App& root);
// `corpus make`, registered on the `corpus` subcommand add_corpus_command creates.
void add_corpus_make_command(CLI::App& corpus);

// `--threads N`, checked alike wherever a job runs on threads; `what` says which ("E-step threads").
inline CLI::Option* add_threads_option(CLI::App* cmd, int& threads, const std::string& what = "Threads") {
  return cmd->add_option("--threads", threads, what + " (0: all cores)")->check(CLI::Range(0, 1024));
}

}  // namespace speechface::app

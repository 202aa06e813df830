// speechface: speech in, a rendered talking 3-D face out. See README.md.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/version.h"

int main(int argc, char** argv) {
  CLI::App root{"speechface: turns recorded speech into a talking 3-D face and renders it offline"};
  root.set_version_flag("--version", std::string("speechface ") + speechface::kVersion);
  root.require_subcommand(1);
  speechface::app::add_doctor_command(root);
  speechface::app::add_render_command(root);
  speechface::app::add_head_command(root);
  speechface::app::add_markers_command(root);
  speechface::app::add_corpus_command(root);
  speechface::app::add_corpus_make_command(*root.get_subcommand("corpus"));
  CLI::App* hmm = root.add_subcommand("hmm", "Phone HMMs: train, align, recognize, score");
  hmm->require_subcommand(1);
  speechface::app::add_hmm_commands(*hmm);
  speechface::app::add_hmm_score_command(*hmm);
  speechface::app::add_model_command(root);
  speechface::app::add_rig_command(root);
  speechface::app::add_face_command(root);
  speechface::app::add_animate_command(root);
  speechface::app::add_export_command(root);
  speechface::app::add_arkit_command(root);
  speechface::app::add_farm_command(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return root.exit(e);
  } catch (const speechface::Error& e) {
    std::fprintf(stderr, "speechface: error: %s\n", e.what());
    // Stopped by Ctrl-C or SIGTERM (the job ended cleanly after the item in hand).
    if (speechface::interrupt_requested()) return 128 + speechface::interrupt_signal();
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refuses (too long, no permission, not a
    // folder): their input, so an error naming it, not an internal one.
    std::fprintf(stderr, "speechface: error: %s: %s\n", e.path1().c_str(), e.code().message().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "speechface: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}

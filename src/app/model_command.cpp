// `speechface model info MODEL`: what a model folder holds (face.json summarised, the other
// files listed), so a user can see what a model was trained on before animating with it.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "core/error.h"
#include "face/model_file.h"

namespace speechface::app {

void add_model_command(CLI::App& root) {
  CLI::App* model = root.add_subcommand("model", "Inspect a trained model folder");
  model->require_subcommand(1);
  auto dir = std::make_shared<std::filesystem::path>();
  CLI::App* info = model->add_subcommand("info", "Summarise a model folder (face.json and the files beside it)");
  info->add_option("MODEL", *dir, "Model folder")->required();
  info->callback([dir] {
    if (!std::filesystem::is_directory(*dir)) throw Error(dir->string() + ": not a folder (expected a model folder)");
    const face::FaceModelFile m = face::read_face_model(*dir);
    std::printf("model           %s\n%s", dir->string().c_str(), face::summarize(m).c_str());
    std::printf("files          ");
    for (const auto& entry : std::filesystem::directory_iterator(*dir))
      std::printf(" %s%s", entry.path().filename().string().c_str(), entry.is_directory() ? "/" : "");
    std::printf("\n");
  });
}

}  // namespace speechface::app

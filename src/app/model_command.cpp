// `speechface model info MODEL`: what a model was trained on, before animating with it;
// printing around pipeline::describe_model_folder.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "pipeline/model_folder.h"

namespace speechface::app {

void add_model_command(CLI::App& root) {
  CLI::App* model = root.add_subcommand("model", "Inspect a trained model folder");
  model->require_subcommand(1);
  auto dir = std::make_shared<std::filesystem::path>();
  CLI::App* info = model->add_subcommand("info", "Summarise a model folder (face.json and the files beside it)");
  info->add_option("MODEL", *dir, "Model folder")->required();
  info->callback([dir] { std::printf("%s", pipeline::describe_model_folder(*dir).c_str()); });
}

}  // namespace speechface::app

// PCA1-3 over time of one utterance: the recording (projected markers) against the paper's
// V and PSV and ours, from the decoded path, like the paper's figures 7 and 8; drawn by
// gnuplot, run without a shell. Names from the corpus reach the script only as quoted data.
#pragma once
#include <filesystem>
#include <string>

#include "face/evaluation.h"
#include "pipeline/model_folder.h"

namespace speechface::pipeline {

void plot_utterance(const SpeechFaceModel& model, const face::EvalUtterance& utterance, const std::filesystem::path& png);

// `text` as a gnuplot single-quoted string literal: quotes doubled (gnuplot's only escape
// inside '...'), control characters (a newline would end the command) shown as '?'.
std::string gnuplot_quote(const std::string& text);

}  // namespace speechface::pipeline

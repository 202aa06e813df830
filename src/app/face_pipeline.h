// Kept only for hmm_command.cpp, which still finds script_text and script_phones here; they
// live in pipeline/speech_input.h now. Remove this header once it includes that one.
#pragma once
#include "pipeline/speech_input.h"
#include "scene/scene.h"

namespace speechface::app {
using pipeline::script_phones;
using pipeline::script_text;
}  // namespace speechface::app

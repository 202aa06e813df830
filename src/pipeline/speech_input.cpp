#include "pipeline/speech_input.h"

#include <cstdio>

#include "audio/audio.h"
#include "core/error.h"
#include "core/file.h"
#include "pipeline/script.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

std::string script_text(const std::string& text, const fs::path& text_file) {
  if (!text.empty() && !text_file.empty()) throw Error("give --text or --text-file, not both");
  return text_file.empty() ? text : read_file(text_file, "the script", kMaxScriptFileBytes);
}

std::vector<std::string> script_phones(const std::string& script, const fs::path& text_file, const std::string& language,
                                       bool word_pauses, const fs::path& wav, const PauseNames& pauses) {
  try {
    if (script.find_first_not_of(" \t\r\n") == std::string::npos)
      throw Error("the script is empty: give what is said, or leave it out to recognise the speech");
    check_script_length(script, audio::duration_seconds(wav));
    return phones_of_text(script, language, word_pauses, pauses);
  } catch (const Error& e) {
    throw Error((text_file.empty() ? std::string("--text") : text_file.string()) + ": " + e.what());
  }
}

ScriptTarget read_script(const ScriptInput& input, const fs::path& wav, const PauseNames& pauses) {
  const std::string script = script_text(input.text, input.text_file);
  ScriptTarget target;
  target.phones = script_phones(script, input.text_file, input.language, input.word_pauses, wav, pauses);
  if (input.language == "en") target.words = script_words(script);
  return target;
}

void set_script(AnimateOptions& options, const ScriptInput& input, const fs::path& wav, const PauseNames& pauses) {
  if (!input.given()) return;
  ScriptTarget script = read_script(input, wav, pauses);
  options.script_phones = std::move(script.phones);
  options.script_words = std::move(script.words);
}

std::string trusted_script_mismatch(const AnimationResult& result) {
  if (result.source != "script" || result.script_check.matches) return "";
  char text[160];
  std::snprintf(text, sizeof text, "the script does not match the audio from %.2f s on; aligned to it anyway (trusted)",
                result.script_check.parting_time_s());
  return text;
}

AnimationResult animate_speech(const fs::path& wav, const fs::path& model, const fs::path& out, AnimateOptions options,
                               const std::string& script, const std::string& language) {
  const SpeechFaceModel speech_face = load_model(model);
  if (!script.empty()) {
    check_script_length(script, audio::duration_seconds(wav));
    options.script_phones = phones_of_text(script, language, kDefaultWordPauses, speech_face.phones.hmms.pauses);
    if (language == "en") options.script_words = script_words(script);
  }
  AnimationResult result = animate_file(wav, speech_face, options);
  write_animation(out, result);
  return result;
}

}  // namespace speechface::pipeline

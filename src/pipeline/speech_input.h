// What a user gives the animate job besides the model: a recording, and its script as text
// or a text file. The script is read and turned into phones here, with errors that name
// where the script came from (--text or the file), so `animate --text`, `hmm align --text`
// and audio-driven scenes refuse a bad script in the same words.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/animate.h"

namespace speechface::pipeline {

// --text / --text-file (or a scene's text / text_file): the script's text, "" when none.
// Both given is an Error; the file is read whole (at most kMaxScriptFileBytes).
std::string script_text(const std::string& text, const std::filesystem::path& text_file);

// The phones (phones_of_text, by `pauses`' names: the model's) of `script` (script_text's)
// for the recording `wav`; an empty
// or unpronounceable text, or one longer than the recording can say (check_script_length),
// is an Error naming `text_file` (empty: the script came from --text).
std::vector<std::string> script_phones(const std::string& script, const std::filesystem::path& text_file,
                                       const std::string& language, bool word_pauses, const std::filesystem::path& wav,
                                       const PauseNames& pauses);

// A script as a user gives it: --text or --text-file, --lang, --word-pauses (one struct the
// commands bind, so `animate --text` and `hmm align --text` read a script alike).
struct ScriptInput {
  std::string text;
  std::filesystem::path text_file;
  bool text_given = false;  // --text was on the command line, even as "": an empty script is an Error, not none
  std::string language = "en";
  bool word_pauses = kDefaultWordPauses;
  bool given() const { return text_given || !text.empty() || !text_file.empty(); }
};

// What a given script aligns to: its phones (script_phones of script_text) for the recording
// `wav` and, for English, its words (script_words), which the mismatch check also hears
// through PocketSphinx. Errors as script_text's and script_phones'.
struct ScriptTarget {
  std::vector<std::string> phones, words;
};
ScriptTarget read_script(const ScriptInput& input, const std::filesystem::path& wav, const PauseNames& pauses);
// The same into an animate job: its script_phones and script_words, when a script is given.
void set_script(AnimateOptions& options, const ScriptInput& input, const std::filesystem::path& wav,
                const PauseNames& pauses);

// With --trust-script a mismatching script is animated anyway: where it parts from the
// audio, for the caller's warning; "" when it matched or there was no script.
std::string trusted_script_mismatch(const AnimationResult& result);

// Speech in `wav` -> the ANIM file `out` (what audio-driven scenes run before they render).
// `script`: the text when known (forced alignment, word pauses on), in `language`; its
// English words are checked against PocketSphinx too. Returns the result written.
AnimationResult animate_speech(const std::filesystem::path& wav, const std::filesystem::path& model,
                               const std::filesystem::path& out, AnimateOptions options,
                               const std::string& script = "", const std::string& language = "en");

}  // namespace speechface::pipeline

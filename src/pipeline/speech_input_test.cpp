#include "pipeline/speech_input.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <fstream>
#include <string>

#include "pipeline/script.h"
#include "scene/animation.h"
#include "testing.h"

namespace speechface::pipeline {
namespace {
namespace fs = std::filesystem;

const fs::path kModel = fs::path(SPEECHFACE_SOURCE_DIR) / "assets/model";

fs::path speech(const fs::path& dir, const std::string& text) {
  const fs::path wav = dir / "speech.wav";
  EXPECT_EQ(std::system(("espeak-ng -v en-us -w '" + wav.string() + "' '" + text + "'").c_str()), 0);
  return wav;
}

TEST(SpeechInput, TheScriptComesFromTheTextOrItsFileNotBoth) {
  testing::TempDir dir;
  EXPECT_EQ(script_text("Papa bought a map.", ""), "Papa bought a map.");
  EXPECT_EQ(script_text("", ""), "");
  std::ofstream(dir.path() / "script.txt") << "A map.\n";
  EXPECT_EQ(script_text("", dir.path() / "script.txt"), "A map.\n");
  EXPECT_EQ(testing::error_message([&] { script_text("A map.", dir.path() / "script.txt"); }),
            "give --text or --text-file, not both");
  EXPECT_NE(testing::error_message([&] { script_text("", dir.path() / "none.txt"); }).find("none.txt"), std::string::npos);
}

// Errors name where the script came from: --text, or its file.
TEST(SpeechInput, ScriptPhonesRefuseAnEmptyOrTooLongScriptByWhereItCameFrom) {
  testing::TempDir dir;
  const fs::path wav = speech(dir.path(), "Papa bought a map.");
  const std::vector<std::string> phones = script_phones("Papa bought a map.", "", "en", kDefaultWordPauses, wav, {});
  EXPECT_EQ(phones, phones_of_text("Papa bought a map.", "en", kDefaultWordPauses));
  EXPECT_EQ(phones.front(), "sil");
  const std::string empty = testing::error_message([&] { script_phones(" \n\t", "", "en", true, wav, {}); });
  EXPECT_EQ(empty.rfind("--text: the script is empty", 0), 0u) << empty;
  const fs::path file = dir.path() / "script.txt";
  const std::string too_long =
      testing::error_message([&] { script_phones(std::string(5000, 'a'), file, "en", true, wav, {}); });
  EXPECT_EQ(too_long.rfind(file.string() + ": ", 0), 0u) << too_long;
}

// A script from the command line: its phones, and its words where PocketSphinx can check them.
TEST(SpeechInput, ReadScriptGivesThePhonesAndTheEnglishWords) {
  testing::TempDir dir;
  const fs::path wav = speech(dir.path(), "Papa bought a map.");
  ScriptInput input;
  EXPECT_FALSE(input.given());
  input.text_given = true;
  EXPECT_TRUE(input.given()) << "--text \"\" is a script (an empty one), not none";
  EXPECT_EQ(testing::error_message([&] { read_script(input, wav, {}); }).rfind("--text: the script is empty", 0), 0u);
  input.text = "Papa bought a map.";
  const ScriptTarget en = read_script(input, wav, {});
  EXPECT_EQ(en.phones, script_phones(input.text, "", "en", kDefaultWordPauses, wav, {}));
  EXPECT_EQ(en.words, script_words(input.text));
  ScriptInput file;
  file.text_file = dir.path() / "script.txt";
  std::ofstream(file.text_file) << "Papa bought a map.\n";
  EXPECT_TRUE(file.given());
  file.word_pauses = false;
  EXPECT_EQ(read_script(file, wav, {}).phones, script_phones(input.text, file.text_file, "en", false, wav, {}));
  input.language = "ja";
  input.text = "これはペンです。";
  const ScriptTarget ja = read_script(input, wav, {});
  EXPECT_FALSE(ja.phones.empty());
  EXPECT_TRUE(ja.words.empty()) << "PocketSphinx hears English only";
}

TEST(SpeechInput, SetScriptFillsAnAnimateJobOnlyWhenAScriptIsGivenByTheModelsPauses) {
  testing::TempDir dir;
  const fs::path wav = speech(dir.path(), "Papa bought a map.");
  AnimateOptions options;
  set_script(options, ScriptInput{}, wav, {});
  EXPECT_FALSE(options.script_phones) << "no script: recognition";
  EXPECT_TRUE(options.script_words.empty());
  ScriptInput input;
  input.text = "Papa bought a map.";
  const PauseNames paper{"silB", "pau"};
  set_script(options, input, wav, paper);
  ASSERT_TRUE(options.script_phones);
  EXPECT_EQ(options.script_phones->front(), "silB");
  EXPECT_EQ(options.script_phones->back(), "silB");
  EXPECT_NE(std::find(options.script_phones->begin(), options.script_phones->end(), "pau"), options.script_phones->end());
  EXPECT_EQ(options.script_words, script_words(input.text));
}

TEST(SpeechInput, ATrustedMismatchSaysWhereTheScriptParts) {
  AnimationResult result;
  result.source = "script";
  result.script_check.matches = false;
  result.script_check.break_time_s = 1.25;
  EXPECT_EQ(trusted_script_mismatch(result),
            "the script does not match the audio from 1.25 s on; aligned to it anyway (trusted)");
  result.script_check.matches = true;
  EXPECT_EQ(trusted_script_mismatch(result), "");
  result.script_check.matches = false;
  result.source = "words";
  EXPECT_EQ(trusted_script_mismatch(result), "") << "no script";
}

// What an audio-driven scene runs: the script aligned, the ANIM file written.
TEST(SpeechInput, AnimateSpeechAlignsTheScriptAndWritesTheAnimation) {
  testing::TempDir dir;
  const fs::path wav = speech(dir.path(), "Papa bought a map.");
  AnimateOptions options;
  options.fps = 30;
  const fs::path out = dir.path() / "anim.json";
  const AnimationResult result = animate_speech(wav, kModel, out, options, "Papa bought a map.", "en");
  EXPECT_EQ(result.source, "script");
  EXPECT_TRUE(result.script_check.matches);
  const scene::Animation anim = scene::read_animation(out);
  EXPECT_EQ(anim.fps, 30.0);
  EXPECT_EQ(anim.frames.size(), result.animation.frames.size());
  const std::string message = testing::error_message(
      [&] { animate_speech(wav, kModel, dir.path() / "x.json", options, std::string(5000, 'a'), "en"); });
  EXPECT_NE(message.find("script"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir.path() / "x.json"));
}

}  // namespace
}  // namespace speechface::pipeline

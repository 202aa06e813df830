// One label reader and one set of pause names, end to end: what `corpus check` accepts is what
// training reads (and the reverse), and a corpus whose silences have other names trains a
// model that animates from a script.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "corpus/corpus.h"
#include "corpus/corpus_check.h"
#include "corpus/generate.h"
#include "corpus/wordlists.h"
#include "hmm/labels.h"
#include "hmm/phone_model.h"
#include "pipeline/animate.h"
#include "pipeline/corpus_speech.h"
#include "pipeline/model_folder.h"
#include "pipeline/script.h"
#include "pipeline/train_face.h"
#include "testing.h"

namespace speechface::pipeline {
namespace {
namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string seconds(int64_t units) {
  char text[32];
  std::snprintf(text, sizeof text, "%.7f", static_cast<double>(units) * 1e-7);
  return text;
}

// The labels of `labels` as an HTK .lab in seconds ("0.0000000 0.4500000 sil").
std::string lab_in_seconds(const std::vector<hmm::Label>& labels) {
  std::string text;
  for (const hmm::Label& l : labels) text += seconds(l.start) + " " + seconds(l.end) + " " + l.name + "\n";
  return text;
}

// The same labels as a Praat TextGrid: the short text format, or the long one.
std::string textgrid(const std::vector<hmm::Label>& labels, bool long_form) {
  const std::string end = seconds(labels.back().end);
  std::string text = long_form ? "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = " + end +
                                     "\ntiers? <exists>\nsize = 1\nitem []:\n    item [1]:\n        class = \"IntervalTier\"\n"
                                     "        name = \"phones\"\n        xmin = 0\n        xmax = " + end +
                                     "\n        intervals: size = " + std::to_string(labels.size()) + "\n"
                               : "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n" + end +
                                     "\n<exists>\n1\n\"IntervalTier\"\n\"phones\"\n0\n" + end + "\n" +
                                     std::to_string(labels.size()) + "\n";
  for (size_t i = 0; i < labels.size(); ++i) {
    const hmm::Label& l = labels[i];
    if (long_form)
      text += "        intervals [" + std::to_string(i + 1) + "]:\n            xmin = " + seconds(l.start) +
              "\n            xmax = " + seconds(l.end) + "\n            text = \"" + l.name + "\"\n";
    else
      text += seconds(l.start) + "\n" + seconds(l.end) + "\n\"" + l.name + "\"\n";
  }
  return text;
}

corpus::Corpus generated_corpus(const fs::path& out, int train, int test) {
  corpus::CorpusMakeOptions make;
  make.out = out;
  make.train = train;
  make.test = test;
  corpus::make_corpus(make);
  return corpus::load_corpus(out);
}

TEST(CorpusLabels, SecondsAndTextGridsPassCorpusCheckAndTrainAsTheUnitsLabDoes) {
  testing::TempDir dir;
  const corpus::Corpus original = generated_corpus(dir.path() / "c", 4, 0);
  const std::vector<hmm::TrainingUtterance> want = load_speech(original, original.train);
  // utt 0 stays in 100 ns units; 1 in seconds; 2 a short TextGrid; 3 a long one.
  for (size_t u = 1; u < 4; ++u) {
    const fs::path lab = original.lab(original.train[u]);
    const std::vector<hmm::Label> labels = hmm::read_htk_lab(lab);
    if (u == 1) {
      write_text(lab, lab_in_seconds(labels));
    } else {
      fs::remove(lab);
      write_text(fs::path(lab).replace_extension(".TextGrid"), textgrid(labels, u == 3));
    }
  }
  const corpus::Corpus relabelled = corpus::load_corpus(dir.path() / "c");
  EXPECT_EQ(relabelled.lab(relabelled.train[2]).extension(), ".TextGrid");
  const corpus::CheckReport report = corpus::check_corpus(relabelled);
  EXPECT_TRUE(report.ok()) << report.to_text();
  const std::vector<hmm::TrainingUtterance> got = load_speech(relabelled, relabelled.train);
  ASSERT_EQ(got.size(), want.size());
  for (size_t u = 0; u < got.size(); ++u) {
    EXPECT_EQ(got[u].phones, want[u].phones) << u;
    EXPECT_EQ(got[u].segments, want[u].segments) << u;  // times to within a frame's rounding: the same frames
  }
  hmm::RecipeOptions recipe;
  recipe.training.mixtures = 1;
  recipe.training.iterations = 1;
  recipe.final_iterations = 1;
  recipe.heldout_fraction = 0;
  const hmm::PhoneModel model = hmm::train_phone_model(got, recipe);
  for (const hmm::TrainingUtterance& u : got)
    for (const std::string& p : u.phones) EXPECT_GE(model.hmms.find(p), 0) << p;

  // The reverse: a label training refuses, corpus check refuses with the same words.
  write_text(relabelled.lab(relabelled.train[1]), "0.0 0.5 sil\n0.5 zero-point-nine AH\n");
  const std::string trained = testing::error_message([&] { load_speech(relabelled, relabelled.train); });
  const corpus::CheckReport refused = corpus::check_corpus(relabelled);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(trained.find(relabelled.lab(relabelled.train[1]).string() + ":2"), std::string::npos) << trained;
  EXPECT_NE(std::find(refused.errors.begin(), refused.errors.end(), trained), refused.errors.end()) << refused.to_text()
                                                                                                    << "\n" << trained;
}

TEST(CorpusLabels, AModelTrainedOnOtherSilenceNamesAnimatesFromAScript) {
  // The paper's labels: silB opens an utterance, silE closes it; this corpus's pause is "pau".
  testing::TempDir dir;
  const corpus::Corpus original = generated_corpus(dir.path() / "c", 12, 0);
  const PauseNames generated;
  for (const std::string& utt : original.train) {
      std::vector<hmm::Label> labels = hmm::read_htk_lab(original.lab(utt));
      for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i].name == generated.silence) labels[i].name = i == 0 ? "silB" : "silE";
        if (labels[i].name == generated.short_pause) labels[i].name = "pau";
      }
      hmm::write_htk_lab(original.lab(utt), labels);
  }
  std::string toml;
  {
    std::ifstream in(dir.path() / "c/corpus.toml");
    for (std::string line; std::getline(in, line);)
      toml += (line.rfind("silence_phones", 0) == 0 ? "silence_phones = [\"silB\", \"silE\", \"pau\"]" : line) + "\n";
  }
  write_text(dir.path() / "c/corpus.toml", toml);
  const corpus::Corpus corpus = corpus::load_corpus(dir.path() / "c");
  EXPECT_TRUE(corpus::check_corpus(corpus).ok()) << corpus::check_corpus(corpus).to_text();

  hmm::RecipeOptions recipe;
  recipe.training.mixtures = 1;
  recipe.training.iterations = 2;
  recipe.final_iterations = 1;
  recipe.heldout_fraction = 0;
  recipe.training.pauses = PauseNames::from_silence_phones(corpus.silence_phones);
  hmm::save_phone_model(dir.path() / "hmm", hmm::train_phone_model(load_speech(corpus, corpus.train), recipe));
  TrainFaceOptions options = default_train_face_options();
  options.face.selection->folds = 3;
  save_model(dir.path() / "model", train_face(corpus, hmm::load_phone_model(dir.path() / "hmm"), options),
             dir.path() / "hmm");
  const SpeechFaceModel model = load_model(dir.path() / "model");
  EXPECT_EQ(model.phones.hmms.pauses.silence, "silB");
  EXPECT_EQ(model.phones.hmms.pauses.short_pause, "pau");

  // The first training word's own text, as a user would type it (its phones all have models).
  const std::string text = corpus::word_prompts(corpus::Language::english).train.front().text;
  AnimateOptions animate;
  animate.script_phones = phones_of_text(text, "en", kDefaultWordPauses, model.phones.hmms.pauses);
  EXPECT_EQ(animate.script_phones->front(), "silB");
  EXPECT_EQ(std::count(animate.script_phones->begin(), animate.script_phones->end(), generated.silence), 0);
  animate.script_check.refuse = false;  // a 12-word model's check limits are not what this test is about
  const AnimationResult r = animate_file(corpus.wav(corpus.train.front()), model, animate);
  EXPECT_EQ(r.source, "script");
  ASSERT_FALSE(r.animation.frames.empty());
  std::vector<std::string> spoken, said;
  for (const face::FrameDebug& f : r.synthesis.track)
    if (!model.phones.hmms.pauses.is_pause(f.phone) && (spoken.empty() || spoken.back() != f.phone)) spoken.push_back(f.phone);
  for (const std::string& p : *animate.script_phones)
    if (!model.phones.hmms.pauses.is_pause(p)) said.push_back(p);
  EXPECT_EQ(spoken, said);
  EXPECT_EQ(r.synthesis.track.front().phone, "silB");
}

}  // namespace
}  // namespace speechface::pipeline

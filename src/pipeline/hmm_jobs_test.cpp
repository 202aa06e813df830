// The `hmm` jobs on real folders: generated corpora (espeak-ng speech, HTK labels), a small
// model trained on them, and ../shared's LJ Speech for the word recogniser.
#include "pipeline/hmm_jobs.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/file.h"
#include "corpus/corpus.h"
#include "corpus/generate.h"
#include "hmm/labels.h"
#include "pipeline/corpus_speech.h"
#include "testing.h"

namespace speechface::pipeline {
namespace {
namespace fs = std::filesystem;

class HmmJobs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    corpus::CorpusMakeOptions make;
    make.out = dir_->path() / "corpus";
    make.train = 12;
    make.test = 2;
    corpus::make_corpus(make);
    hmm::RecipeOptions recipe;
    recipe.training.mixtures = 1;
    recipe.training.iterations = 2;
    recipe.final_iterations = 1;
    recipe.heldout_fraction = 0;
    const std::vector<fs::path> folders{make.out};
    model_ = new hmm::PhoneModel(train_hmms(read_training_speech(folders, "train"), folders, recipe).model);
  }
  static void TearDownTestSuite() {
    delete model_;
    delete dir_;
  }
  static fs::path corpus_dir() { return dir_->path() / "corpus"; }
  static testing::TempDir* dir_;
  static hmm::PhoneModel* model_;
};
testing::TempDir* HmmJobs::dir_ = nullptr;
hmm::PhoneModel* HmmJobs::model_ = nullptr;

TEST_F(HmmJobs, FoldersWithOneSilenceSetTrainOneModelAndAnotherSetIsRefusedByName) {
  EXPECT_EQ(model_->info["data"], fs::absolute(corpus_dir()).lexically_normal().string());
  const TrainingSpeech both = read_training_speech({corpus_dir(), corpus_dir()}, "train");
  EXPECT_EQ(both.utterances.size(), 24u);
  EXPECT_EQ(both.pauses.silence, PauseNames{}.silence);

  testing::TempDir other;
  fs::copy(corpus_dir(), other.path() / "c", fs::copy_options::recursive);
  std::string toml = read_file(other.path() / "c/corpus.toml", "corpus.toml");
  toml.replace(toml.find("silence_phones"), toml.find('\n', toml.find("silence_phones")) - toml.find("silence_phones"),
               "silence_phones = [\"pau\"]");
  std::ofstream(other.path() / "c/corpus.toml") << toml;
  const std::string message =
      testing::error_message([&] { read_training_speech({corpus_dir(), other.path() / "c"}, "train"); });
  EXPECT_NE(message.find((other.path() / "c").string() + ": its silence phones differ"), std::string::npos) << message;
  EXPECT_EQ(read_training_speech({other.path() / "c"}, "train").pauses.silence, "pau");
}

TEST_F(HmmJobs, AlignFolderWritesEachUtterancesLabelsInItsOwnPhones) {
  testing::TempDir out;
  size_t reported = 0;
  align_folder(*model_, corpus_dir(), "train", out.path(), false, false, 0, [&](size_t done, size_t of) {
    EXPECT_EQ(done, reported + 1);
    EXPECT_EQ(of, 12u);
    reported = done;
  });
  EXPECT_EQ(reported, 12u);
  const corpus::Corpus corpus = corpus::load_corpus(corpus_dir());
  for (const std::string& utt : corpus.train) {
    std::vector<std::string> given, aligned;
    for (const hmm::Label& l : hmm::read_labels(corpus.lab(utt))) given.push_back(l.name);
    for (const hmm::Label& l : hmm::read_labels(out.path() / (utt + ".lab"))) aligned.push_back(l.name);
    std::erase(given, PauseNames{}.short_pause);  // a tee pause may take no frame
    std::erase(aligned, PauseNames{}.short_pause);
    EXPECT_EQ(aligned, given) << utt;
  }
}

TEST_F(HmmJobs, BoundariesAreLearntFromTimedLabelsAndRefusedWithout) {
  testing::TempDir model;
  hmm::save_phone_model(model.path(), *model_);
  const LearntBoundaries learnt = learn_boundaries(model.path(), corpus_dir(), "train");
  EXPECT_EQ(learnt.file, model.path() / hmm::kBoundaryOffsetsFile);
  EXPECT_TRUE(fs::exists(learnt.file));
  EXPECT_FALSE(learnt.summary.empty());

  // The same corpus with its times taken away has no phone starts to learn from.
  testing::TempDir untimed;
  fs::copy(corpus_dir(), untimed.path() / "c", fs::copy_options::recursive);
  const corpus::Corpus corpus = corpus::load_corpus(untimed.path() / "c");
  for (const std::string& utt : corpus.train) {
    std::vector<hmm::Label> labels = hmm::read_labels(corpus.lab(utt));
    for (hmm::Label& l : labels) l.start = l.end = -1;
    hmm::write_htk_lab(corpus.lab(utt), labels);
  }
  const std::string message = testing::error_message([&] { learn_boundaries(model.path(), untimed.path() / "c", "train"); });
  EXPECT_NE(message.find("no phone starts with times"), std::string::npos) << message;
}

TEST_F(HmmJobs, ASpeakersSpeechIsLabelledOrNotButNotBoth) {
  const corpus::Corpus corpus = corpus::load_corpus(corpus_dir());
  EXPECT_EQ(speaker_speech(corpus_dir(), "test", {}).size(), 2u);
  const std::vector<hmm::TrainingUtterance> unlabelled = speaker_speech({}, "train", {corpus.wav(corpus.test.front())});
  ASSERT_EQ(unlabelled.size(), 1u);
  EXPECT_TRUE(unlabelled.front().phones.empty());
  EXPECT_GT(unlabelled.front().features.rows(), 10);
  EXPECT_THROW(speaker_speech(corpus_dir(), "train", {corpus.wav(corpus.test.front())}), Error);
  EXPECT_THROW(speaker_speech({}, "train", {}), Error);
}

TEST_F(HmmJobs, RecognitionIsByTheOwnHmmsWhenThereAreNoOthersAndSaysWhatAdaptationDid) {
  const corpus::Corpus corpus = corpus::load_corpus(corpus_dir());
  const fs::path wav = corpus.wav(corpus.train.front());
  const Recognition plain = recognize_recording(*model_, std::nullopt, wav, std::nullopt);
  EXPECT_EQ(plain.hmms, model_);
  EXPECT_TRUE(plain.adaptation.empty());
  EXPECT_FALSE(plain.path.frames.empty());
  SpeakerOptions vtln;
  vtln.adaptation = Adaptation::vtln;
  const Recognition adapted = recognize_recording(*model_, std::nullopt, wav, vtln);
  EXPECT_EQ(adapted.hmms, model_);
  EXPECT_NE(adapted.adaptation.find("VTLN"), std::string::npos) << adapted.adaptation;  // a warp, or why none
  EXPECT_EQ(adapted.path.frames.size(), plain.path.frames.size());
}

TEST(HmmJobsWords, WordLabelsAreTimedWordsWithTheirPosteriors) {
  SPEECHFACE_REQUIRE_SHARED_DATA(shared);
  const fs::path wav = shared / "ljspeech/wav/LJ001-0001.wav";
  ASSERT_TRUE(fs::exists(wav)) << wav;
  const std::string text = word_label_text(words::WordRecognizer(), wav);
  std::istringstream lines(text);
  int count = 0;
  long long last_end = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    std::istringstream fields(line);
    long long start = -1, end = -1;
    std::string word;
    double posterior = -1;
    ASSERT_TRUE(fields >> start >> end >> word >> posterior) << line;
    EXPECT_GE(start, last_end) << line;
    EXPECT_GT(end, start) << line;
    EXPECT_GE(posterior, 0.0);
    EXPECT_LE(posterior, 1.0);
    last_end = end;
  }
  EXPECT_GE(count, 5) << text;  // "printing, in the only sense with which we are at present concerned, ..."
  EXPECT_NE(text.find(" printing "), std::string::npos) << text;
}

}  // namespace
}  // namespace speechface::pipeline

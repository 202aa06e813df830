// The pipeline's jobs on a tiny generated corpus (espeak-ng speech + articulatory markers):
// train_face with cross-validation, animate (recognised and script-guided), evaluate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "audio/audio.h"
#include "audio/features.h"
#include "core/error.h"
#include "corpus/corpus.h"
#include "corpus/espeak_speech.h"
#include "corpus/generate.h"
#include "hmm/phone_model.h"
#include "hmm/score.h"
#include "hmm/training_data.h"
#include "pipeline/alignment.h"
#include "pipeline/animate.h"
#include "pipeline/corpus_speech.h"
#include "pipeline/evaluate.h"
#include "pipeline/hmm_jobs.h"
#include "pipeline/model_folder.h"
#include "pipeline/plot.h"
#include "pipeline/script.h"
#include "pipeline/train_face.h"
#include "hmm/synthetic_test_data.h"
#include "testing.h"

namespace speechface::pipeline {
namespace {
namespace fs = std::filesystem;

class PipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    corpus::CorpusMakeOptions make;
    make.out = dir_->path() / "corpus";
    make.train = 24;
    make.test = 6;
    corpus::make_corpus(make);
    corpus_ = new corpus::Corpus(corpus::load_corpus(make.out));
    hmm::RecipeOptions recipe;
    recipe.training.mixtures = 1;
    recipe.training.iterations = 2;
    recipe.final_iterations = 1;
    recipe.heldout_fraction = 0;  // every phone of the tiny corpus must get a model
    const auto speech = load_speech(*corpus_, corpus_->train);
    hmm::save_phone_model(dir_->path() / "hmm", hmm::train_phone_model(speech, recipe));
    TrainFaceOptions options = default_train_face_options();
    options.face.selection->folds = 3;
    const face::FaceModelFile face = train_face(*corpus_, hmm::load_phone_model(dir_->path() / "hmm"), options);
    save_model(dir_->path() / "model", face, dir_->path() / "hmm");
    model_ = new SpeechFaceModel(load_model(dir_->path() / "model"));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete corpus_;
    delete dir_;
  }
  static testing::TempDir* dir_;
  static corpus::Corpus* corpus_;
  static SpeechFaceModel* model_;
};
testing::TempDir* PipelineTest::dir_ = nullptr;
corpus::Corpus* PipelineTest::corpus_ = nullptr;
SpeechFaceModel* PipelineTest::model_ = nullptr;

TEST_F(PipelineTest, TrainFaceRecordsTheCrossValidatedChoice) {
  const face::MethodSelection& s = model_->face.selection;
  ASSERT_FALSE(s.method.empty());
  EXPECT_EQ(s.folds, 3);
  EXPECT_NO_THROW(face::parse_method(s.method));
  // Every candidate family was scored, and the winner is the lowest E among those allowed.
  bool map = false, mge = false, plain = false;
  for (const face::CvCandidate& c : s.candidates) {
    EXPECT_GT(c.error_mm, 0) << c.method;
    map = map || c.method.find("-map") != std::string::npos;
    mge = mge || c.method.find("-mge") != std::string::npos;
    plain = plain || c.method == "psv";
  }
  EXPECT_TRUE(map && mge && plain);
  double psv_closure = -1;
  for (const face::CvCandidate& c : s.candidates)
    if (c.method == "psv") psv_closure = c.closure_mm;
  for (const face::CvCandidate& c : s.candidates) {
    if (psv_closure < 0 || (c.closure_mm >= 0 && c.closure_mm <= psv_closure)) {
      EXPECT_GE(c.error_mm, s.error_mm - 1e-12) << c.method;
    }
  }
  // The model folder round-trips the selection and the shrinkage.
  EXPECT_EQ(face::face_model_from_json(face::face_model_to_json(model_->face), "x").selection, s);
  EXPECT_EQ(model_->face.tables.shrinkage, s.shrinkage);
  // Each *-map method carries its own CV-best shrinkage: no candidate of that method has a
  // lower held-out E.
  EXPECT_EQ(model_->face.tables.method_shrinkage, s.method_shrinkage);
  ASSERT_EQ(s.method_shrinkage.size(), 4u) << "sv-map, psv-map and their -mlpg forms";
  // The PSV level was also tried with no PSV contexts at all (psv-map = sv-map).
  int without_psv = 0;
  for (const face::CvCandidate& c : s.candidates) without_psv += c.method == "psv-map" && c.shrinkage == face::kNoPsvContexts;
  EXPECT_EQ(without_psv, 1);
  for (const auto& [method, tau] : s.method_shrinkage) {
    double own = -1;
    for (const face::CvCandidate& c : s.candidates)
      if (c.method == method && c.shrinkage == tau) own = c.error_mm;
    ASSERT_GT(own, 0) << method;
    for (const face::CvCandidate& c : s.candidates) {
      if (c.method == method) {
        EXPECT_GE(c.error_mm, own) << method << " at " << c.shrinkage;
      }
    }
  }
  EXPECT_EQ(resolve_method(model_->face, ""), face::parse_method(s.method));
  EXPECT_EQ(resolve_method(model_->face, "v"), face::Method::v);
}

TEST_F(PipelineTest, TrainingNeverReadsTheTestList) {
  // A copy of the corpus whose open-set files are all garbage trains the same model.
  const fs::path copy = dir_->path() / "corpus-broken-test";
  fs::copy(corpus_->root, copy, fs::copy_options::recursive);
  for (const std::string& u : corpus_->test) {
    for (const fs::path& f : {copy / "wav" / (u + ".wav"), copy / "lab" / (u + ".lab")}) {
      std::ofstream(f, std::ios::trunc) << "not what it claims to be";
    }
    std::ofstream(copy / "markers" / (u + ".trc"), std::ios::trunc) << "junk";
  }
  const corpus::Corpus broken = corpus::load_corpus(copy);
  TrainFaceOptions options = default_train_face_options();
  options.face.selection->folds = 3;
  const face::FaceModelFile again = train_face(broken, model_->phones, options);
  EXPECT_EQ(face::face_model_to_json(again), face::face_model_to_json(model_->face));
}

TEST_F(PipelineTest, FewerThanTwoFoldsTrainWithoutSelection) {
  // `face train --folds 1`: no cross-validation (one fold cannot hold any utterance out).
  TrainFaceOptions options = default_train_face_options();
  options.face.selection->folds = 1;
  const face::FaceModelFile model = train_face(*corpus_, model_->phones, options);
  EXPECT_TRUE(model.selection.method.empty());
  EXPECT_EQ(model.selection.folds, 0);
}

// `corpus make --audio-from` on a corpus folder: its first recordings, aligned with the HMMs
// of a model folder, move the articulatory model.
TEST_F(PipelineTest, MakeCorpusFromAudioTakesTheFirstRecordingsAlignedByTheModel) {
  corpus::CorpusMakeOptions options;
  options.out = dir_->path() / "from-audio";
  options.train = 2;
  options.test = 1;
  const corpus::CorpusSummary s = make_corpus_from_audio(options, corpus_->root, dir_->path() / "hmm");
  EXPECT_EQ(s.train, 2);
  EXPECT_EQ(s.test, 1);
  EXPECT_GT(s.audio_seconds, 0);
  const corpus::Corpus made = corpus::load_corpus(options.out);
  EXPECT_EQ(made.train.size(), 2u);
  EXPECT_EQ(made.test.size(), 1u);
}

TEST_F(PipelineTest, AnimateRecognisedSpeech) {
  const std::string utt = corpus_->test.front();
  AnimateOptions options;
  options.fps = 25;
  const AnimationResult r = animate_file(corpus_->wav(utt), *model_, options);
  EXPECT_EQ(r.source, "recognised");
  EXPECT_EQ(r.method, face::parse_method(model_->face.selection.method));
  EXPECT_EQ(static_cast<long>(r.animation.frames.size()), std::lround(r.duration_s * 25));
  EXPECT_EQ(r.animation.components, model_->face.pca.num_components());
  ASSERT_GT(r.synthesis.track.size(), 0u);
  // The mouth moves during the word and rests at the closed mouth before it.
  double speech = 0;
  for (const scene::FaceState& f : r.animation.frames) speech = std::max<double>(speech, std::abs(f.weights[0]));
  EXPECT_GT(speech, 0.5);
  EXPECT_LT(std::abs(r.animation.frames.front().weights[0]), 0.5 * speech);
}

TEST_F(PipelineTest, ScriptGuidedAnimationFollowsTheScript) {
  const std::string utt = corpus_->test.front();
  const auto speech = load_speech(*corpus_, {utt});
  AnimateOptions options;
  options.script_phones = speech.front().phones;  // the corpus's own phones
  options.method = "v";
  const AnimationResult r = animate_file(corpus_->wav(utt), *model_, options);
  EXPECT_EQ(r.source, "script");
  EXPECT_TRUE(r.script_check.matches) << r.script_check.worst_gap;
  std::printf("correct script: worst window median gap %.2f, mean gap %.2f\n", r.script_check.worst_gap, r.script_check.mean_gap);
  // The debug output says what the check measured.
  const nlohmann::json debug = debug_json(r);
  ASSERT_TRUE(debug.contains("script_check"));
  EXPECT_TRUE(debug["script_check"]["matches"].get<bool>());
  EXPECT_DOUBLE_EQ(debug["script_check"]["mean_gap"].get<double>(), r.script_check.mean_gap);
  EXPECT_DOUBLE_EQ(debug["script_check"]["worst_window_gap"].get<double>(), r.script_check.worst_gap);
  EXPECT_FALSE(debug_json(animate_file(corpus_->wav(utt), *model_, AnimateOptions{})).contains("script_check"));
  // The debug track's phone sequence is the script's (silences aside).
  std::vector<std::string> seen;
  for (const face::FrameDebug& f : r.synthesis.track)
    if ((seen.empty() || seen.back() != f.phone)) seen.push_back(f.phone);
  std::vector<std::string> expected;
  for (const std::string& p : speech.front().phones) if (p != "sp") expected.push_back(p);
  std::vector<std::string> got;
  for (const std::string& p : seen) if (p != "sp") got.push_back(p);
  EXPECT_EQ(got, expected);
}

TEST_F(PipelineTest, AWrongScriptIsRefusedWithTheTimeWhereItBreaks) {
  // The longest test word's audio against a script of other, unrelated words.
  const std::string utt = corpus_->test.back();
  AnimateOptions options;
  options.script_phones = phones_of_text("zoo, zoo, zoo, zoo, zoo, zoo", "en");
  const std::string message = testing::error_message([&] { animate_file(corpus_->wav(utt), *model_, options); });
  EXPECT_NE(message.find("does not match the audio from"), std::string::npos) << message;
  EXPECT_NE(message.find(corpus_->wav(utt).string()), std::string::npos) << message;
}

TEST_F(PipelineTest, ATrustedWrongScriptIsAlignedAndMarkedAsNotMatching) {
  const std::string utt = corpus_->test.back();
  AnimateOptions options;
  options.script_phones = phones_of_text("zoo, zoo, zoo, zoo, zoo, zoo", "en");
  options.script_check.refuse = false;
  const AnimationResult r = animate_file(corpus_->wav(utt), *model_, options);
  EXPECT_EQ(r.source, "script");
  EXPECT_FALSE(r.script_check.matches);
  bool says_zoo = false;
  for (const face::FrameDebug& f : r.synthesis.track) says_zoo = says_zoo || f.phone == "Z" || f.phone == "UW";
  EXPECT_TRUE(says_zoo) << "the animation follows the trusted script";
}

TEST(Script, EmptyOrUnpronounceableTextIsAnError) {
  EXPECT_NE(testing::error_message([] { phones_of_text("  \n", "en"); }).find("empty"), std::string::npos);
  const std::string dots = testing::error_message([] { phones_of_text("...", "en"); });
  EXPECT_NE(dots.find("nothing espeak-ng can pronounce"), std::string::npos) << dots;
  EXPECT_NE(testing::error_message([] { phones_of_text(" ", "en"); }).find("empty"),
            std::string::npos);
  const std::vector<std::string> phones = phones_of_text("Map the mouth.", "en");
  EXPECT_EQ(phones.front(), "sil");
  EXPECT_EQ(phones.back(), "sil");
  EXPECT_EQ(std::vector<std::string>(phones.begin() + 1, phones.begin() + 4), (std::vector<std::string>{"M", "AE", "P"}));
}

TEST(Script, WordPausesSitBetweenWordsOnly) {
  const std::vector<std::string> plain = phones_of_text("Map the mouth.", "en");
  const std::vector<std::string> paused = phones_of_text("Map the mouth.", "en", true);
  EXPECT_EQ(std::count(plain.begin(), plain.end(), "sp"), 0);
  EXPECT_EQ(std::count(paused.begin(), paused.end(), "sp"), 2) << "one between each two of three words";
  std::vector<std::string> without = paused;
  std::erase(without, "sp");
  EXPECT_EQ(without, plain) << "the same phones otherwise";
  const auto first_pause = std::find(paused.begin(), paused.end(), "sp");
  EXPECT_EQ(*(first_pause - 1), "P") << "after 'map'";
  EXPECT_EQ(*(first_pause + 1), "DH") << "before 'the'";
  // Japanese words too ("hashi o miru": three words).
  const std::vector<std::string> ja = phones_of_text("はし を みる", "ja", true);
  EXPECT_EQ(std::count(ja.begin(), ja.end(), "sp"), 2);
}

TEST_F(PipelineTest, AlignScriptGivesThePhonesOfTheScriptInOrder) {
  const std::string utt = corpus_->test.front();
  const auto speech = load_speech(*corpus_, {utt});
  const ScriptAlignment a = align_script(model_->phones, speech.front().features, speech.front().phones);
  ASSERT_EQ(a.path.frames.size(), static_cast<size_t>(speech.front().features.rows()));
  std::vector<std::string> got, expected;
  for (const hmm::PhoneSegment& p : a.path.phones)
    if (model_->phones.hmms.model_name(p.model) != "sil") got.push_back(model_->phones.hmms.model_name(p.model));
  for (const std::string& p : speech.front().phones)
    if (p != "sil" && p != "sp") expected.push_back(p);
  std::erase(got, "sp");
  EXPECT_EQ(got, expected);
  EXPECT_TRUE(a.check.matches);
}

TEST_F(PipelineTest, EvaluateReportsTheDefaultMethodAndEveryMethod) {
  const Evaluation e = evaluate(*model_, *corpus_);
  EXPECT_EQ(e.closed.names, corpus_->train);
  EXPECT_EQ(e.open.names, corpus_->test);
  for (const face::Method m : face::all_methods()) {
    EXPECT_GT(e.table.closed.at(face::to_string(m)), 0);
    EXPECT_GT(e.table.open.at(face::to_string(m)), 0);
  }
  EXPECT_EQ(e.table.default_method, model_->face.selection.method);
  const auto j = e.table.to_json();
  EXPECT_EQ(j.at("default_method"), model_->face.selection.method);
  EXPECT_GT(j.at("cross_validation").at("error_mm").get<double>(), 0);
}

TEST(Evaluate, FindDecodedLooksInTheOpenSetFirstThenTheClosed) {
  Evaluation e;
  e.closed.decoded = {{"a", Eigen::MatrixXd::Zero(1, 1), {}, {}}, {"b", Eigen::MatrixXd::Zero(2, 1), {}, {}}};
  e.open.decoded = {{"b", Eigen::MatrixXd::Zero(3, 1), {}, {}}};
  ASSERT_NE(find_decoded(e, "a"), nullptr);
  EXPECT_EQ(find_decoded(e, "a"), &e.closed.decoded[0]);
  EXPECT_EQ(find_decoded(e, "b"), &e.open.decoded[0]);
  EXPECT_EQ(find_decoded(e, "c"), nullptr);
  EXPECT_EQ(find_decoded(e, ""), nullptr);
}

TEST_F(PipelineTest, WriteAnimationIsJsonWithTheDebugTrackOrCsvBesideIt) {
  AnimateOptions options;
  const AnimationResult r = animate_file(corpus_->wav(corpus_->train.front()), *model_, options);
  write_animation(dir_->path() / "a.json", r);
  write_animation(dir_->path() / "a.csv", r);
  EXPECT_EQ(scene::read_animation(dir_->path() / "a.json").frames.size(), r.animation.frames.size());
  EXPECT_EQ(scene::read_animation(dir_->path() / "a.csv").frames.size(), r.animation.frames.size());
  EXPECT_TRUE(fs::exists(dir_->path() / "a.csv.debug.csv"));
}

TEST_F(PipelineTest, FindSpeechReadsACorpusFolderThroughTheCorpusReader) {
  const hmm::UtteranceFiles train = find_speech(corpus_->root, "train");
  EXPECT_EQ(train.names, corpus_->train);
  EXPECT_EQ(train.silence_phones, corpus_->silence_phones);
  ASSERT_EQ(train.wavs.size(), train.size());
  EXPECT_EQ(train.labels.front(), corpus_->lab(corpus_->train.front()));
  EXPECT_EQ(find_speech(corpus_->root, "test").names, corpus_->test);
  EXPECT_THROW(find_speech(corpus_->root, "dev"), Error);
  EXPECT_THROW(find_speech(corpus_->root / "missing"), Error);
}

TEST(CorpusSpeech, ACorpusFolderWithAMissingMarkerFileIsRefusedAsCorpusCheckWould) {
  // Strict like corpus::load_corpus: the same folder cannot train HMMs and fail face training.
  testing::TempDir dir;
  corpus::CorpusMakeOptions make;
  make.out = dir.path() / "c";
  make.train = 3;
  make.test = 1;
  corpus::make_corpus(make);
  const corpus::Corpus corpus = corpus::load_corpus(make.out);
  fs::remove(corpus.markers(corpus.train.front()));
  try {
    find_speech(make.out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(corpus.train.front()), std::string::npos) << e.what();
  }
}

TEST(CorpusSpeech, TheLjSpeechLayoutIsReadAsAnAdapter) {
  SPEECHFACE_REQUIRE_SHARED_DATA(shared);
  const hmm::UtteranceFiles files = find_speech(shared / "ljspeech");
  ASSERT_GE(files.size(), 100u);
  EXPECT_TRUE(std::is_sorted(files.names.begin(), files.names.end()));
  EXPECT_EQ(files.labels.front(), shared / "ljspeech/phones" / (files.names.front() + ".txt"));
  EXPECT_EQ(files.silence_phones, default_silence_phones());
}

TEST(Plot, GnuplotQuotingKeepsNamesAsData) {
  EXPECT_EQ(gnuplot_quote("x';system(\"touch${IFS}pwned\");a='"), "'x'';system(\"touch${IFS}pwned\");a='''");
  EXPECT_EQ(gnuplot_quote("a\nb\\c$(id)"), "'a?b\\c$(id)'");
}

TEST_F(PipelineTest, PlotWithAHostileUtteranceNameRunsNothing) {
  if (!fs::exists("/usr/bin/gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const Evaluation e = evaluate(*model_, *corpus_);
  face::EvalUtterance u = e.open.decoded.front();
  const fs::path out = dir_->path() / "plots $(touch pwned2) 'q'";
  fs::create_directories(out);
  for (const std::string name : {"x';system(\"touch${IFS}pwned\");a='", "a\"b\\c\n$(touch pwned3)"}) {
    u.name = name;
    plot_utterance(*model_, u, out / "p.png");
    EXPECT_TRUE(fs::exists(out / "p.png"));
  }
  for (const fs::path& where : {fs::current_path(), out, dir_->path()})
    for (const char* f : {"pwned", "pwned2", "pwned3"}) EXPECT_FALSE(fs::exists(where / f)) << where / f;
}



SpeechFaceModel shipped_model() { return load_model(std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets/model"); }

// 16 kHz float samples of `text` said by generated speaker `speaker_seed`.
std::vector<float> generated_speech(const std::string& text, uint64_t speaker_seed, uint64_t utterance_seed) {
  const corpus::SyntheticSpeaker speaker = corpus::make_synthetic_speaker(corpus::Language::english, speaker_seed);
  const corpus::GeneratedUtterance u = corpus::generate_utterance(corpus::Language::english, text, speaker, utterance_seed);
  std::vector<float> samples;
  for (const int16_t x : u.samples) samples.push_back(static_cast<float>(x) / 32768.0f);
  return samples;
}

TEST(ShippedModel, AModelWithoutTheNewKeysLoadsAndAnimatesAsBefore) {
  const SpeechFaceModel model = shipped_model();
  if (model.face.selection.method.empty()) {
    EXPECT_EQ(resolve_method(model.face, ""), face::Method::psv_mge);  // the default before selection existed
    EXPECT_EQ(model.face.tables.shrinkage, 0);
  }
  // 0.3 s of silence: recognised as silence, the face stays at the closed mouth.
  const Eigen::MatrixXf features = audio::compute_features(std::vector<float>(4800, 0.0f));
  const AnimationResult r = animate(features, 0.3, model, {}, "silence");
  EXPECT_EQ(r.animation.frames.size(), 8u);
  // ... and the mouth it names: every frame looked up as the silence, every weight within
  // 5 % of its component's range of the closed-mouth base (an open vowel sits at 30-90 %).
  for (const face::FrameDebug& f : r.synthesis.track) EXPECT_EQ(f.phone, model.phones.hmms.pauses.silence);
  const face::PcaFaceBasis& pca = model.face.pca;
  for (const scene::FaceState& f : r.animation.frames)
    for (std::size_t k = 0; k < f.weights.size(); ++k)
      EXPECT_LT(std::abs(f.weights[k]), 0.05 * (pca.weight_max(static_cast<Eigen::Index>(k)) -
                                                pca.weight_min(static_cast<Eigen::Index>(k))))
          << "component " << k + 1;
}



// A real recording of a speaker the shipped model never heard: Debian's pocketsphinx-testdata
// "cards" clips (installed by tools/install-deps.sh), 1-3.5 s each.
std::filesystem::path other_voice_clip(const std::string& name) {
  return std::filesystem::path("/usr/share/pocketsphinx/test/data/cards") / name;
}

// Issue 34: a reader neither HMM set was trained on (pocketsphinx-testdata's cards clips) is
// heard by the many voices' HMMs, and their phone loop gets more of the transcripts' dictionary
// phones right than the model's own HMMs do on the same clips.
// `model info`: the summary and the folder's entries in name order; a file is no model folder.
TEST(ModelFolder, DescribeSummarisesFaceJsonAndListsTheFolder) {
  const fs::path shipped = fs::path(SPEECHFACE_SOURCE_DIR) / "assets/model";
  const std::string text = describe_model_folder(shipped);
  EXPECT_EQ(text.rfind("model           " + shipped.string() + "\n" +
                           face::summarize(face::read_face_model(shipped)) + "files           ", 0), 0u) << text;
  EXPECT_NE(text.find(" face.json hmmdefs.mmf info.json many-voices/ phones.list\n"), std::string::npos) << text;
  EXPECT_EQ(testing::error_message([&] { describe_model_folder(shipped / "face.json"); }),
            (shipped / "face.json").string() + ": not a folder (expected a model folder)");
}

TEST(ManyVoices, AVoiceNeitherModelHeardGoesToTheManyVoicesAndIsRecognisedBetter) {
  const std::filesystem::path list = other_voice_clip("cards.transcription");
  if (!std::filesystem::exists(list)) GTEST_SKIP() << "pocketsphinx-testdata is not installed";
  const SpeechFaceModel model = shipped_model();
  ASSERT_TRUE(model.many_voices) << "assets/model/many-voices is missing";
  const words::Pronunciations dictionary = words::read_dictionary(words::default_model_dir() / "cmudict-en-us.dict");
  hmm::ScoreResult own, heard;
  std::ifstream in(list);
  std::string line;
  int clips = 0;
  while (std::getline(in, line)) {
    // "<s> ten of clubs  </s> (001)"
    const std::size_t open = line.find("<s>"), close = line.find("</s>"), id = line.rfind('(');
    ASSERT_TRUE(open != std::string::npos && close != std::string::npos && id != std::string::npos) << line;
    const std::string text = line.substr(open + 3, close - open - 3);
    const Eigen::MatrixXf features = audio::read_features(other_voice_clip(line.substr(id + 1, 3) + ".wav")).features;
    const hmm::PhoneModel& hearing = model.hearing(features);
    EXPECT_TRUE(model.is_many_voices(hearing)) << line;
    std::vector<hmm::Label> ref;
    for (const std::string& p : phones_of_transcript(text, dictionary)) ref.push_back({.name = p});
    const auto phones_of = [&](const hmm::PhoneModel& m) {
      std::vector<hmm::Label> out;
      for (const hmm::PhoneSegment& p : hmm::recognize_path(m.hmms, m.bigram, features, m.decode).phones)
        out.push_back({.name = m.hmms.model_name(p.model)});
      return hmm::normalise_for_scoring(out);
    };
    own += hmm::score_sequences(hmm::normalise_for_scoring(ref), phones_of(model.phones));
    heard += hmm::score_sequences(hmm::normalise_for_scoring(ref), phones_of(hearing));
    ++clips;
  }
  ASSERT_GE(clips, 5);
  EXPECT_GT(heard.accuracy(), own.accuracy() + 5) << own.n << " phones";
}

// `face train --hmm MODEL` brings MODEL's many voices along; HMMs of other phones given as
// the many voices are refused, naming them, before anything is written.
TEST(ManyVoices, SavingAModelCarriesTheManyVoicesAndRefusesOtherPhones) {
  const std::filesystem::path shipped_dir = std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets/model";
  const SpeechFaceModel shipped = shipped_model();
  testing::TempDir dir;
  save_model(dir.path() / "carried", shipped.face, shipped_dir);
  EXPECT_TRUE(load_model(dir.path() / "carried").many_voices.has_value());
  const hmm::HmmSet other = hmm::testdata::true_models();
  hmm::save_phone_model(dir.path() / "other", {other, hmm::PhoneBigram::uniform(other.model_count()), {}, {}});
  const std::string message =
      testing::error_message([&] { save_model(dir.path() / "refused", shipped.face, shipped_dir, dir.path() / "other"); });
  EXPECT_NE(message.find((dir.path() / "other").string()), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "refused" / "face.json"));
}

// ... and the voice the model's own HMMs were made for (LJ Speech, in both sets' training)
// stays with them: the many voices' HMMs, spread over 250 speakers, hear it worse.
TEST(ManyVoices, TheOwnHmmsKeepTheVoiceTheyKnowBest) {
  SPEECHFACE_REQUIRE_SHARED_DATA(shared);
  const SpeechFaceModel model = shipped_model();
  ASSERT_TRUE(model.many_voices);
  const hmm::UtteranceFiles files = find_speech(shared / "ljspeech", "train");
  ASSERT_GE(files.wavs.size(), 3u);
  for (std::size_t i = files.wavs.size() - 3; i < files.wavs.size(); ++i) {
    const Eigen::MatrixXf features = audio::read_features(files.wavs[i]).features;
    EXPECT_FALSE(model.is_many_voices(model.hearing(features))) << files.wavs[i];
    EXPECT_GT(hmm::heard_log_likelihood(model.phones, features), hmm::heard_log_likelihood(*model.many_voices, features));
  }
}

// Issue 36: espeak-ng's English voices, which PocketSphinx mishears (so the frame check
// decides), are accepted with their own text and refused with another sentence's, as
// `animate --text` runs (words heard, frame check with the HMMs that hear the voice).
// `animate --text TEXT` as the command runs it (its words heard too), with `adaptation` (the
// command's default unless said), without the eyes' and brows' motion.
AnimateOptions script_options(const std::string& text, Adaptation adaptation = parse_adaptation(kDefaultAdaptation)) {
  AnimateOptions options;
  options.script_phones = phones_of_text(text, "en", kDefaultWordPauses);
  options.script_words = script_words(text);
  options.speaker.adaptation = adaptation;
  options.eyes.enabled = false;
  options.brows.enabled = false;
  return options;
}

TEST(ScriptOnSyntheticVoices, EspeakNgsEnglishVoicesPassTheirOwnTextAndNotAnothers) {
  const SpeechFaceModel model = shipped_model();
  testing::TempDir dir;
  const std::vector<std::string> texts{"hello world, this is a test",
                                       "please call stella and ask her to bring these things with her from the store"};
  const auto animate_with = [&](const std::filesystem::path& wav, const std::string& text) {
    return animate_file(wav, model, script_options(text));
  };
  struct Case {
    std::string voice, own, other;
  };
  std::vector<Case> cases;
  std::size_t i = 0;  // the voices take turns with the two sentences
  for (const std::string voice : {"en", "en-us", "en-gb-x-rp", "en+f3", "en-us+m3"}) {
    cases.push_back({voice, texts[i], texts[1 - i]});
    i = 1 - i;
  }
  // Refused by its own text while the mean had an absolute limit alone (3.53 nats/frame here
  // against 3.4, unwarped): a voice the HMMs follow poorly, whose every script falls far (its
  // null, the script backwards, 6.9); by the share of its null (0.51 unwarped, 0.41 on the
  // VTLN-warped features animate checks now) it matches. As espeak-ng's command line says it:
  // AHighVoicesScriptIsCheckedOnFeaturesWarpedToIt.
  cases.push_back({"en+f3", "the birch canoe slid on the smooth planks", texts[0]});
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const corpus::EspeakUtterance said = corpus::synthesize_with_espeak(c.own, {.name = c.voice});
    const std::filesystem::path wav = dir.path() / (c.voice + "_" + std::to_string(k) + ".wav");
    corpus::write_wav(wav, said.samples, said.sample_rate);
    EXPECT_NO_THROW({
      const AnimationResult r = animate_with(wav, c.own);
      std::printf("%s: \"%s\": mean gap %.2f, null %.2f, worst window %.2f\n", c.voice.c_str(), c.own.c_str(),
                  r.script_check.mean_gap, r.script_check.null_mean_gap, r.script_check.worst_gap);
      if (k + 1 == cases.size()) {
        EXPECT_GT(r.script_check.mean_gap, ScriptCheckOptions{}.max_mean_gap) << "the null decides";
      }
    }) << c.voice << ": " << c.own;
    const std::string refused = testing::error_message([&] { animate_with(wav, c.other); });
    EXPECT_NE(refused.find("does not match the audio"), std::string::npos) << c.voice << ": " << refused;
  }
}

// Issue 36: the birch canoe as espeak-ng's command line says it with en+f3 (faster and higher
// than the library's call above): checked on the features as they are, its right script fell
// to 0.56 of its null, over the 0.55 limit, and was refused; on features warped to the voice
// (VTLN chosen on free recognition, warp 0.90) it is 0.44, while another sentence still falls
// as far as its null.
TEST(ScriptOnSyntheticVoices, AHighVoicesScriptIsCheckedOnFeaturesWarpedToIt) {
  const SpeechFaceModel model = shipped_model();
  testing::TempDir dir;
  const std::string own = "the birch canoe slid on the smooth planks", other = "glue the sheet to the dark blue background";
  const fs::path wav = dir.path() / "en_f3_birch.wav";
  ASSERT_EQ(std::system(("espeak-ng -v en+f3 -w '" + wav.string() + "' '" + own + "'").c_str()), 0);
  ASSERT_EQ(std::string(kDefaultAdaptation), "on");
  const AnimationResult r = animate_file(wav, model, script_options(own));
  std::printf("%s; mean gap %.2f, null %.2f\n", r.adaptation.c_str(), r.script_check.mean_gap, r.script_check.null_mean_gap);
  EXPECT_TRUE(r.script_check.matches);
  EXPECT_NE(r.adaptation.find("VTLN warp 0.9"), std::string::npos) << r.adaptation;
  EXPECT_LT(r.script_check.mean_share(), ScriptCheckOptions{}.max_mean_share);
  EXPECT_NE(testing::error_message([&] { animate_file(wav, model, script_options(other)); }).find("does not match the audio"),
            std::string::npos);
  // MLLR alone (no warp) leaves this voice's right script where a wrong one lies.
  AnimateOptions mllr_only = script_options(own, Adaptation::mllr);
  mllr_only.script_check.refuse = false;
  const AnimationResult unwarped = animate_file(wav, model, mllr_only);
  EXPECT_GT(unwarped.script_check.mean_share(), r.script_check.mean_share() + 0.05);
  // `hmm align --text` checks as `animate --text` does.
  ScriptInput script;
  script.text = own;
  const RecordingAlignment aligned = align_recording(model.phones, model.many_voices, wav, script, {}, dir.path(), false, false);
  EXPECT_TRUE(aligned.aligned.check.matches);
  EXPECT_NEAR(aligned.aligned.check.mean_gap, r.script_check.mean_gap, 1e-9);
  EXPECT_NE(aligned.adaptation.find("VTLN warp 0.9"), std::string::npos) << aligned.adaptation;
}

TEST(ScriptOnAnotherVoice, ItsOwnShortScriptPassesAndASimilarWrongOneIsRefused) {
  const std::filesystem::path wav = other_voice_clip("003.wav");  // "seven of clubs"
  if (!std::filesystem::exists(wav)) GTEST_SKIP() << "pocketsphinx-testdata is not installed";
  const SpeechFaceModel model = shipped_model();
  const Eigen::MatrixXf features = audio::read_features(wav).features;
  const ScriptAlignment own = align_script(model.phones, features, phones_of_text("seven of clubs", "en", true));
  EXPECT_TRUE(own.check.matches);
  EXPECT_TRUE(own.mllr.adapted) << own.mllr.reason;
  const std::string message =
      testing::error_message([&] { align_script(model.phones, features, phones_of_text("five five", "en", true)); });
  EXPECT_NE(message.find("does not match the audio from"), std::string::npos) << message;
}

TEST(ScriptOnAnotherVoice, TheWholeClipsMeanCatchesAMismatchWithoutAnyWindow) {
  const std::filesystem::path wav = other_voice_clip("005.wav");  // "eight of spades four of clubs seven of hearts"
  if (!std::filesystem::exists(wav)) GTEST_SKIP() << "pocketsphinx-testdata is not installed";
  const SpeechFaceModel model = shipped_model();
  const Eigen::MatrixXf features = audio::read_features(wav).features;
  ScriptCheckOptions mean_only;
  mean_only.max_window_gap = 1e9;
  const ScriptAlignment own = align_script(
      model.phones, features, phones_of_text("eight of spades four of clubs seven of hearts", "en", true), mean_only);
  EXPECT_LT(own.check.mean_gap, mean_only.max_mean_gap);
  const std::string message = testing::error_message(
      [&] { align_script(model.phones, features, phones_of_text("go forward ten meters", "en", true), mean_only); });
  EXPECT_NE(message.find("over the whole clip"), std::string::npos) << message;
  EXPECT_NE(message.find("does not match the audio from"), std::string::npos) << message;
}

TEST(ScriptOnAnotherVoice, TheModelsCalibratedLimitsReplaceTheDefaults) {
  const std::filesystem::path wav = other_voice_clip("003.wav");  // "seven of clubs"
  if (!std::filesystem::exists(wav)) GTEST_SKIP() << "pocketsphinx-testdata is not installed";
  SpeechFaceModel model = shipped_model();
  const Eigen::MatrixXf features = audio::read_features(wav).features;
  const std::vector<std::string> wrong = phones_of_text("five five", "en", true);
  // Limits so loose that nothing is refused: the wrong script passes, and says how far off it is.
  model.phones.info["script_check"] = {{"max_mean_gap", 1e6}, {"max_window_gap", 1e6}};
  const ScriptAlignment loose = align_script(model.phones, features, wrong);
  EXPECT_TRUE(loose.check.matches);
  EXPECT_GT(loose.check.worst_gap, ScriptCheckOptions{}.max_window_gap);
  // Asked not to use the model's limits, the defaults refuse it again.
  ScriptCheckOptions defaults;
  defaults.model_limits = false;
  EXPECT_NE(testing::error_message([&] { align_script(model.phones, features, wrong, defaults); }).find("does not match"),
            std::string::npos);
}

// A model's limits are worked out from the evidence its calibration kept, against today's
// defaults: a model whose own labels fell far gets raised limits, one whose evidence is thin
// or contradicted the defaults, and a calibration that kept only limits those limits.
TEST(ScriptCalibration, AModelsLimitsComeFromTheEvidenceItsCalibrationKept) {
  hmm::PhoneModel model;
  const ScriptCheckOptions defaults;
  EXPECT_EQ(with_model_limits(model).max_mean_gap, defaults.max_mean_gap);  // not calibrated
  model.info["script_check"] = {{"utterances", 20}, {"adapted", 20}, {"shared", 20},
                                {"own_mean_max", 4.0},  {"wrong_mean_min", 9.0},
                                {"own_window_max", 12.0}, {"wrong_window_min", 10.0},  // contradicted
                                {"own_share_max", 0.9},  {"wrong_share_min", 1.3},
                                {"max_mean_gap", 1.0},  {"max_window_gap", 1.0}};     // written by older defaults
  const ScriptCheckOptions limits = with_model_limits(model);
  EXPECT_DOUBLE_EQ(limits.max_mean_gap, std::max(defaults.max_mean_gap, std::min(1.25 * 4.0, 0.5 * (4.0 + 9.0))));
  EXPECT_DOUBLE_EQ(limits.max_window_gap, defaults.max_window_gap);
  EXPECT_DOUBLE_EQ(limits.max_mean_share, std::max(defaults.max_mean_share, std::min(1.25 * 0.9, 0.5 * (0.9 + 1.3))));
  model.info["script_check"]["adapted"] = 1e300;  // a count no int holds: as many as it holds
  EXPECT_DOUBLE_EQ(with_model_limits(model).max_mean_gap, limits.max_mean_gap);
  model.info["script_check"]["adapted"] = 3;  // too few to raise the mean's limit
  EXPECT_DOUBLE_EQ(with_model_limits(model).max_mean_gap, defaults.max_mean_gap);
  model.info["script_check"] = {{"max_mean_gap", 5.5}, {"max_window_gap", 9.5}};  // limits only
  EXPECT_DOUBLE_EQ(with_model_limits(model).max_mean_gap, 5.5);
  EXPECT_DOUBLE_EQ(with_model_limits(model).max_window_gap, 9.5);
  ScriptCheckOptions own;
  own.model_limits = false;
  EXPECT_DOUBLE_EQ(with_model_limits(model, own).max_mean_gap, defaults.max_mean_gap);
}

TEST(ScriptCalibration, TheShippedModelsOwnSpeechStaysUnderItsLimitsAndWrongLabelsAbove) {
  SPEECHFACE_REQUIRE_SHARED_DATA(shared);
  const SpeechFaceModel model = shipped_model();
  hmm::UtteranceFiles files = find_speech(shared / "ljspeech", "train");
  files.names.resize(6), files.wavs.resize(6), files.labels.resize(6);
  const ScriptCheckCalibration c = calibrate_script_check(model.phones, hmm::load_utterances(files, 2), 2);
  EXPECT_EQ(c.utterances, 6);
  EXPECT_EQ(c.adapted, 6);  // LJ Speech clips are several seconds long
  EXPECT_LT(c.own_mean_max, ScriptCheckOptions{}.max_mean_gap);
  EXPECT_GT(c.wrong_mean_min, c.own_mean_max);
  EXPECT_GT(c.wrong_window_min, c.own_window_max);
  // Limits never fall below the defaults, and stay below what every wrong script scored.
  EXPECT_GE(c.max_mean_gap, ScriptCheckOptions{}.max_mean_gap);
  EXPECT_GE(c.max_window_gap, ScriptCheckOptions{}.max_window_gap);
  EXPECT_LT(c.max_window_gap, c.wrong_window_min);
  // The mean's share of each utterance's null: small for its own labels, near 1 for another's.
  EXPECT_EQ(c.shared, 6);
  EXPECT_LT(c.own_share_max, ScriptCheckOptions{}.max_mean_share);
  EXPECT_GT(c.wrong_share_min, c.own_share_max);
  EXPECT_GE(c.max_mean_share, ScriptCheckOptions{}.max_mean_share);
  EXPECT_LT(c.max_mean_share, c.wrong_share_min);
  // Too few utterances to judge by: the defaults.
  files.names.resize(2), files.wavs.resize(2), files.labels.resize(2);
  const ScriptCheckCalibration few = calibrate_script_check(model.phones, hmm::load_utterances(files, 2), 2);
  EXPECT_EQ(few.max_mean_gap, ScriptCheckOptions{}.max_mean_gap);
  EXPECT_EQ(few.max_window_gap, ScriptCheckOptions{}.max_window_gap);
}

TEST(Speaker, AdaptationOnASecondOfAudioFallsBackToTheUnadaptedModelAndSaysSo) {
  const SpeechFaceModel model = shipped_model();
  const std::vector<float> samples = generated_speech("pie", 3, 1);
  SpeakerOptions options;
  options.adaptation = Adaptation::on;
  const SpeakerRecognition r = recognize_speaker(model.phones, samples, options);
  EXPECT_NE(r.note.find("no VTLN"), std::string::npos) << r.note;
  EXPECT_NE(r.note.find("no MLLR"), std::string::npos) << r.note;
  EXPECT_EQ(r.warp, 1.0f);
  const hmm::DecodedPath plain =
      hmm::recognize_path(model.phones.hmms, model.phones.bigram, audio::compute_features(samples), model.phones.decode);
  EXPECT_EQ(r.path.frames, plain.frames);
  EXPECT_THROW(parse_adaptation("auto-ish"), Error);
}

TEST(Speaker, VtlnAndMllrAdaptToASentenceAndKeepTheWarpOfTheTrainingVoice) {
  // A sentence of the shipped model's own kind of speech (espeak-ng en-us): enough speech to
  // adapt, and VTLN should find no better warp than about 1.
  const SpeechFaceModel model = shipped_model();
  const std::vector<float> samples =
      generated_speech("Map the mouth, open the jaw, and close the lips before the vowels.", 1, 2);
  SpeakerOptions options;
  options.adaptation = Adaptation::on;
  const SpeakerRecognition r = recognize_speaker(model.phones, samples, options);
  EXPECT_TRUE(r.mllr.adapted) << r.note;
  EXPECT_GT(r.mllr.log_likelihood_after, r.mllr.log_likelihood_before) << r.note;
  EXPECT_NEAR(r.warp, 1.0f, 0.061f) << r.note;
  EXPECT_NE(r.note.find("VTLN warp"), std::string::npos) << r.note;
}



TEST(Speaker, AdaptToSpeakerPoolsRecordingsSupervisedOrNot) {
  const hmm::HmmSet set = hmm::testdata::true_models();
  hmm::HmmSet shifted = set;  // another speaker: every mean moved by +1.5
  for (std::size_t s = 0; s < shifted.states().size(); ++s)
    for (hmm::Gaussian& g : shifted.state(static_cast<int>(s)).gmm.components) g.mean.array() += 1.5;
  hmm::PhoneModel model{set, hmm::PhoneBigram::uniform(set.model_count()), {}, {}};
  std::vector<hmm::TrainingUtterance> labelled, unlabelled;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    hmm::TrainingUtterance u = hmm::testdata::draw(shifted, {"sil", "a", "b", "c", "d", "sil"}, seed).utterance;
    u.segments.clear();
    labelled.push_back(u);
    u.phones.clear();
    unlabelled.push_back(u);
  }
  hmm::AdaptationOptions options;
  options.blocks = {{0, 4}};
  for (const auto* speech : {&labelled, &unlabelled}) {
    hmm::AdaptationReport report;
    const hmm::PhoneModel adapted = adapt_to_speaker(model, *speech, options, &report);
    ASSERT_TRUE(report.adapted) << report.reason;
    EXPECT_GT(report.log_likelihood_after, report.log_likelihood_before + 0.5);
    const Eigen::VectorXd moved = adapted.hmms.states()[4].gmm.components[0].mean - set.states()[4].gmm.components[0].mean;
    EXPECT_NEAR(moved.mean(), 1.5, 0.3);
  }
}


// Issue 34: without a script, English speech of a voice the model never heard goes through
// PocketSphinx's words, whose phones our HMMs align. On a real LibriSpeech reader the
// animation's phones then follow the transcript's far better than the phone loop's do.
std::vector<std::string> phone_runs(const face::Synthesis& s, const std::string& silence, const std::string& pause) {
  std::vector<std::string> runs;
  for (std::size_t i = 0; i < s.track.size(); ++i)
    if ((i == 0 || s.track[i].phone != s.track[i - 1].phone) && s.track[i].phone != silence && s.track[i].phone != pause)
      runs.push_back(s.track[i].phone);
  return runs;
}

// The share of `ref`'s phones that an alignment (Levenshtein) of `hyp` against it gets right.
double phone_accuracy(const std::vector<std::string>& ref, const std::vector<std::string>& hyp) {
  std::vector<std::vector<int>> d(ref.size() + 1, std::vector<int>(hyp.size() + 1));
  for (std::size_t i = 0; i <= ref.size(); ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= hyp.size(); ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= ref.size(); ++i)
    for (std::size_t j = 1; j <= hyp.size(); ++j)
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (ref[i - 1] == hyp[j - 1] ? 0 : 1)});
  return 1.0 - static_cast<double>(d[ref.size()][hyp.size()]) / static_cast<double>(ref.size());
}

TEST(Words, AnotherVoiceWithoutAScriptFollowsItsWordsBetterThanThePhoneLoop) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const fs::path clip = data / "librispeech" / "flac" / "1069-133699-0000.flac";
  ASSERT_TRUE(fs::exists(clip)) << clip;
  const SpeechFaceModel model = shipped_model();
  const hmm::HmmSet& set = model.phones.hmms;
  AnimateOptions script;
  std::ifstream text_file(data / "librispeech" / "text" / "1069-133699-0000.txt");
  std::string text;
  std::getline(text_file, text);
  script.script_phones = phones_of_text(text, "en", kDefaultWordPauses);
  script.script_check.refuse = false;
  const AnimationResult reference = animate_file(clip, model, script);
  AnimateOptions words, phones;
  words.recognizer = Recognizer::words;
  phones.recognizer = Recognizer::phones;
  const AnimationResult by_words = animate_file(clip, model, words), by_phones = animate_file(clip, model, phones);
  EXPECT_EQ(by_words.source, "words");
  EXPECT_GT(by_words.words.size(), 5u);
  const auto ref = phone_runs(reference.synthesis, set.pauses.silence, set.pauses.short_pause);
  const double a_words = phone_accuracy(ref, phone_runs(by_words.synthesis, set.pauses.silence, set.pauses.short_pause));
  const double a_phones = phone_accuracy(ref, phone_runs(by_phones.synthesis, set.pauses.silence, set.pauses.short_pause));
  EXPECT_GT(a_words, 0.6) << "phone loop: " << a_phones;
  EXPECT_GT(a_words, a_phones + 0.2);
}

// Where PocketSphinx hears the words right, the face without a script is the script's face:
// the heard words are read as a script is (espeak-ng), not by the dictionary variant the
// decoder picked ("or(2)" = ER, "thirty" with a D, "and" as AH N D). pocketsphinx-testdata's
// clips, a reader neither HMM set heard.
TEST(Words, RightWordsGiveTheScriptsPhones) {
  const SpeechFaceModel model = shipped_model();
  const hmm::HmmSet& set = model.phones.hmms;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"numbers", "thirty three four or six ninety two"},
                                   {"something", "go somewhere and do something"}}) {
    std::ifstream in("/usr/share/pocketsphinx/test/data/" + name + ".raw", std::ios::binary);
    std::vector<float> samples;
    for (std::int16_t v = 0; in.read(reinterpret_cast<char*>(&v), sizeof v);) samples.push_back(static_cast<float>(v) / 32768.0f);
    ASSERT_GT(samples.size(), 16000u) << name << ": pocketsphinx-testdata is not installed (tools/install-deps.sh)";
    const Eigen::MatrixXf features = audio::compute_features(samples);
    const double seconds = static_cast<double>(samples.size()) / 16000.0;
    AnimateOptions words, script;
    words.recognizer = Recognizer::words;
    const AnimationResult heard = animate(features, seconds, model, words, name, samples);
    ASSERT_EQ(heard.source, "words") << name;
    std::vector<std::string> spelled;
    for (const words::RecognizedWord& w : heard.words) spelled.push_back(w.word);
    ASSERT_EQ(spelled, script_words(text)) << name << ": PocketSphinx misheard, so this clip cannot tell";
    script.script_phones = phones_of_text(text, "en", kDefaultWordPauses, set.pauses);
    script.script_check.refuse = false;
    const AnimationResult scripted = animate(features, seconds, model, script, name, samples);
    EXPECT_EQ(phone_runs(heard.synthesis, set.pauses.silence, set.pauses.short_pause),
              phone_runs(scripted.synthesis, set.pauses.silence, set.pauses.short_pause))
        << name;
  }
}

// Words the audio does not follow (a recogniser's mistake, here another sentence's words),
// which PocketSphinx is unsure of, are caught by the same check as a wrong script: the phone
// loop instead, never silence. (Sure words stand even where the frames doubt them: the frame
// check misjudges voices the HMMs never heard, issue 36.)
TEST(Words, WordsTheAudioDoesNotFollowFallBackToThePhoneLoop) {
  const std::vector<float> samples = generated_speech("the quick brown fox jumps over the lazy dog", 1, 3);
  const SpeechFaceModel model = shipped_model();
  AnimateOptions o;
  o.recognizer = Recognizer::words;
  std::vector<words::RecognizedWord> wrong;
  for (const char* w : {"she", "sells", "sea", "shells", "by", "the", "sea", "shore", "all", "summer", "long"}) {
    words::RecognizedWord r;
    r.word = w;
    r.posterior = 0.3;
    wrong.push_back(r);
  }
  const words::WordRecognizer recognizer;
  for (words::RecognizedWord& r : wrong) r.phones = recognizer.dictionary().entries.at(r.word);
  o.heard_words = wrong;
  const double seconds = static_cast<double>(samples.size()) / 16000.0;
  const AnimationResult fallback = animate(audio::compute_features(samples), seconds, model, o, "fox", samples);
  EXPECT_EQ(fallback.source, "recognised");
  const auto& track = fallback.synthesis.track;
  EXPECT_GT(std::count_if(track.begin(), track.end(),
                          [&](const face::FrameDebug& f) { return !model.phones.hmms.is_pause(model.phones.hmms.find(f.phone)); }),
            static_cast<long>(track.size() / 3))
      << "the fallback is the phone loop's speech, not silence";
  // The right words pass.
  o.heard_words = recognizer.recognize(samples);
  EXPECT_EQ(animate(audio::compute_features(samples), seconds, model, o, "fox", samples).source, "words");
}

// Words the audio follows only in part (PocketSphinx unsure, its last words wrong): the phone
// loop stands in where they part, the right words keep their phones elsewhere; never silence.
TEST(Words, WordsTheAudioFollowsInPartKeepThatPart) {
  const std::vector<float> samples = generated_speech("the quick brown fox jumps over the lazy dog", 1, 3);
  const SpeechFaceModel model = shipped_model();
  const hmm::HmmSet& set = model.phones.hmms;
  const words::WordRecognizer recognizer;
  std::vector<words::RecognizedWord> heard;
  for (const char* w : {"the", "quick", "brown", "fox", "jumps", "over", "the", "sea", "shells", "she", "sells"}) {
    words::RecognizedWord r;
    r.word = w;
    r.posterior = 0.3;
    r.phones = recognizer.dictionary().entries.at(r.word);
    heard.push_back(r);
  }
  AnimateOptions o;
  o.recognizer = Recognizer::words;
  o.heard_words = heard;
  const Eigen::MatrixXf features = audio::compute_features(samples);
  const double seconds = static_cast<double>(samples.size()) / 16000.0;
  const AnimationResult r = animate(features, seconds, model, o, "fox", samples);
  ASSERT_EQ(r.source, "words");
  ASSERT_FALSE(r.loop_stretches.empty()) << "the wrong words' stretch goes to the phone loop";
  const int frames = static_cast<int>(features.rows());
  int looped = 0;
  for (const ScriptCheck::Stretch& s : r.loop_stretches) {
    EXPECT_GT(s.first, frames * 2 / 5) << "the right words' part keeps them";
    looped += s.last - s.first;
  }
  EXPECT_LE(looped, frames / 2);
  // Before the first stretch: the right words' phones.
  face::Synthesis head = r.synthesis;
  head.track.resize(static_cast<std::size_t>(r.loop_stretches.front().first));
  const std::vector<std::string> runs = phone_runs(head, set.pauses.silence, set.pauses.short_pause);
  const std::vector<std::string> quick_brown_fox = {"K", "W", "IH", "K", "B", "R", "AW", "N", "F", "AA", "K", "S"};
  EXPECT_NE(std::search(runs.begin(), runs.end(), quick_brown_fox.begin(), quick_brown_fox.end()), runs.end());
  // In the stretches: the phone loop's states, as the phone loop alone animates them.
  AnimateOptions loop;
  loop.recognizer = Recognizer::phones;
  loop.posterior_scale = 0;
  const AnimationResult by_loop = animate(features, seconds, model, loop, "fox", samples);
  int speech = 0;
  for (const ScriptCheck::Stretch& s : r.loop_stretches)
    for (int t = s.first; t < s.last; ++t) {
      const auto i = static_cast<std::size_t>(t);
      EXPECT_EQ(r.synthesis.track[i].phone, by_loop.synthesis.track[i].phone) << "frame " << t;
      speech += set.is_pause(set.find(r.synthesis.track[i].phone)) ? 0 : 1;
    }
  EXPECT_GT(speech, looped / 2) << "the stand-in is speech, not silence";
}

// Silence, a tone or noise holds no words: the closed mouth (every frame the silence).
TEST(Words, NoWordsGiveTheClosedMouth) {
  const SpeechFaceModel model = shipped_model();
  AnimateOptions o;
  o.recognizer = Recognizer::words;
  std::vector<float> noise(16000 * 2);
  std::uint32_t x = 12345;
  for (float& v : noise) {
    x = x * 1664525u + 1013904223u;
    v = 0.1f * (static_cast<float>(x >> 8) / 8388608.0f - 1.0f);
  }
  for (const std::vector<float>& samples : {std::vector<float>(16000 * 2, 0.0f), noise}) {
    const AnimationResult r = animate(audio::compute_features(samples), 2.0, model, o, "quiet", samples);
    EXPECT_EQ(r.source, "words");
    EXPECT_TRUE(r.words.empty());
    for (const face::FrameDebug& f : r.synthesis.track) EXPECT_EQ(f.phone, model.phones.hmms.pauses.silence);
  }
}

}  // namespace
}  // namespace speechface::pipeline

namespace speechface::pipeline {
namespace {

TEST(ScriptWords, SpelledAsPocketSphinxSpellsThem) {
  EXPECT_EQ(script_words("Mrs. Lynde's \"house\" -- by the brook; 'so' it's"),
            (std::vector<std::string>{"mrs", "lynde's", "house", "by", "the", "brook", "so", "it's"}));
  EXPECT_TRUE(script_words(" ,. ").empty());
}

std::vector<words::RecognizedWord> heard_of(const std::string& text) {
  std::vector<words::RecognizedWord> out;
  double t = 0;
  for (const std::string& w : script_words(text)) {
    words::RecognizedWord r;
    r.word = w, r.start_s = t, r.end_s = t + 0.3, r.posterior = 0.9;
    t += 0.4;
    out.push_back(r);
  }
  return out;
}

TEST(ScriptWords, AgreementCountsSharedWordsOverTheLargerSide) {
  const auto script = script_words("the quick brown fox jumps over the lazy dog");
  const WordCheck same = check_script_words(script, heard_of("the quick brown fox jumps over the lazy dog"));
  EXPECT_DOUBLE_EQ(same.agreement, 1.0);
  EXPECT_TRUE(same.matches && same.decides);
  EXPECT_LT(same.run_s, 0);
  const WordCheck misheard = check_script_words(script, heard_of("a quick brown box jumps over the lazy dog"));
  EXPECT_NEAR(misheard.agreement, 7.0 / 9.0, 1e-12);
  EXPECT_TRUE(misheard.matches);
  const WordCheck other = check_script_words(script, heard_of("she sells sea shells by the sea shore all summer"));
  EXPECT_FALSE(other.matches);
  EXPECT_GE(other.parting_s, 0.0);
  // A script that lacks the recording's second sentence: agreement high on what it has, but
  // a stretch of heard words it does not share, and where it starts.
  const WordCheck short_script =
      check_script_words(script, heard_of("the quick brown fox jumps over the lazy dog and then it ran far away"));
  EXPECT_NEAR(short_script.run_s, 9 * 0.4, 1e-9);
  EXPECT_EQ(short_script.longest_run, 6);
  EXPECT_NEAR(short_script.run_share(), 6.0 / 15.0, 1e-12);
  EXPECT_TRUE(short_script.parts(true));
  EXPECT_FALSE(short_script.parts(false));
  EXPECT_FALSE(misheard.parts(true));
  // Too few words to judge, or words PocketSphinx is unsure of: the frame check decides.
  EXPECT_FALSE(check_script_words(script_words("hello there"), heard_of("good night")).decides);
  std::vector<words::RecognizedWord> unsure = heard_of("she sells sea shells by the sea shore all summer");
  for (words::RecognizedWord& w : unsure) w.posterior = 0.2;
  EXPECT_FALSE(check_script_words(script, unsure).decides);
  EXPECT_TRUE(check_script_words(script, unsure).matches);
}

// Issue 36 on real voices the model never heard (LibriSpeech readers): each clip's own
// transcript is accepted, another reader's refused with the time they part, a script that
// lost its second half refused, and a second of silence and noise before the speech is not
// taken for a mismatch.
class ScriptOnManyVoices : public ::testing::Test {
 protected:
  static std::string text_of(const fs::path& data, const std::string& id) {
    std::ifstream in(data / "librispeech" / "text" / (id + ".txt"));
    std::string t;
    std::getline(in, t);
    return t;
  }
};

TEST_F(ScriptOnManyVoices, OwnScriptsPassOthersAndHalvesAreRefused) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const SpeechFaceModel model = shipped_model();
  const std::vector<std::string> ids = {"1069-133699-0000", "1088-129236-0000", "1183-124566-0000"};
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const fs::path clip = data / "librispeech" / "flac" / (ids[k] + ".flac");
    ASSERT_TRUE(fs::exists(clip)) << clip;
    const AnimationResult own = animate_file(clip, model, script_options(text_of(data, ids[k])));
    ASSERT_TRUE(own.word_check.has_value());
    EXPECT_TRUE(own.script_check.matches) << ids[k] << ": agreement " << own.word_check->agreement;
    const std::string swapped = text_of(data, ids[(k + 1) % ids.size()]);
    const std::string refused = testing::error_message([&] { animate_file(clip, model, script_options(swapped)); });
    EXPECT_NE(refused.find("the script does not match the audio from"), std::string::npos) << ids[k] << ": " << refused;
    std::vector<std::string> half = script_words(text_of(data, ids[k]));
    half.resize(half.size() / 2);
    std::string half_text;
    for (const std::string& w : half) half_text += w + " ";
    const std::string halved = testing::error_message([&] { animate_file(clip, model, script_options(half_text)); });
    EXPECT_NE(halved.find("does not match the audio from"), std::string::npos) << ids[k] << ": " << halved;
  }
}

// The frame check alone (what decides where PocketSphinx does not follow the voice) on two
// readers where its absolute limits failed: 254's own script, whose edited pause (digital
// silence, 3.34-3.58 s) made a window 16 nats/frame below free recognition, is accepted; 1040
// read with 1069's script, under both absolute limits (mean 3.36, worst window 7.7), is
// refused by the share of its null (3.50).
TEST_F(ScriptOnManyVoices, TheFrameCheckHoldsWhereItsAbsoluteLimitsFailed) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const SpeechFaceModel model = shipped_model();
  auto frames_only = [&](const std::string& clip, const std::string& text) {
    const Eigen::MatrixXf features = audio::read_features(data / "librispeech" / "flac" / (clip + ".flac")).features;
    const hmm::Hearing hearing = model.hear(features);
    ScriptCheckOptions options;
    options.refuse = false;
    return align_script(*hearing.model, features, phones_of_text(text_of(data, text), "en", kDefaultWordPauses), options,
                        hearing.heard ? &*hearing.heard : nullptr)
        .check;
  };
  const ScriptCheck own = frames_only("254-12312-0000", "254-12312-0000");
  EXPECT_TRUE(own.matches) << "worst window " << own.worst_gap << " at " << own.worst_window_s << " s";
  const ScriptCheck wrong = frames_only("1040-133433-0000", "1069-133699-0000");
  EXPECT_FALSE(wrong.matches) << "mean " << wrong.mean_gap << ", null " << wrong.null_mean_gap;
  EXPECT_LT(wrong.worst_gap, ScriptCheckOptions{}.max_window_gap) << "no window catches it: the mean does";
  EXPECT_GT(wrong.mean_share(), ScriptCheckOptions{}.max_mean_share);
}

TEST_F(ScriptOnManyVoices, LeadingSilenceAndNoiseAreNotAMismatch) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const SpeechFaceModel model = shipped_model();
  const std::string id = "1088-129236-0000";
  std::vector<float> samples(16000, 0.0f);
  std::uint32_t x = 7;
  for (std::size_t i = 8000; i < samples.size(); ++i) {  // half a second of quiet noise
    x = x * 1664525u + 1013904223u;
    samples[i] = 0.01f * (static_cast<float>(x >> 8) / 8388608.0f - 1.0f);
  }
  const std::vector<float> speech = audio::read_speech(data / "librispeech" / "flac" / (id + ".flac"));
  samples.insert(samples.end(), speech.begin(), speech.end());
  const AnimationResult r = animate(audio::compute_features(samples), static_cast<double>(samples.size()) / 16000.0,
                                    model, script_options(text_of(data, id)), id, samples);
  EXPECT_TRUE(r.script_check.matches);
}

}  // namespace
}  // namespace speechface::pipeline

namespace speechface::pipeline {
namespace {
// Issue 33: an utterance the calibration cannot use is named in its report, not dropped.
TEST(ScriptCalibration, AnUtteranceItCannotUseIsNamed) {
  const SpeechFaceModel model = shipped_model();
  hmm::TrainingUtterance tiny;
  tiny.name = "three-frames";
  tiny.features = Eigen::MatrixXf::Zero(3, model.phones.hmms.dimension());
  tiny.phones = {"sil", "AA", "B", "K", "D", "EH", "sil"};
  const ScriptCheckCalibration c = calibrate_script_check(model.phones, {tiny}, 1);
  ASSERT_EQ(c.skipped.size(), 1u);
  EXPECT_NE(c.skipped[0].find("three-frames: its labels do not align"), std::string::npos) << c.skipped[0];
  EXPECT_EQ(c.to_json()["skipped"].size(), 1u);
}
}  // namespace
}  // namespace speechface::pipeline

namespace speechface::pipeline {
// A transcript's phones: the dictionary's first pronunciation, espeak-ng for a word it lacks,
// a tee pause between words, silence at both ends; an empty transcript is an error.
TEST(Transcribe, PhonesOfATranscriptFromTheDictionaryAndEspeak) {
  words::Pronunciations dict;
  dict.entries["hello"] = {"HH", "AH", "L", "OW"};
  dict.entries["hello(2)"] = {"HH", "EH", "L", "OW"};
  std::vector<std::string> spelled;
  const std::vector<std::string> p = phones_of_transcript("HELLO ZORBLAT", dict, &spelled);
  ASSERT_GE(p.size(), 8u);
  EXPECT_EQ(std::vector<std::string>(p.begin(), p.begin() + 6), (std::vector<std::string>{"sil", "HH", "AH", "L", "OW", "sp"}));
  EXPECT_EQ(p.back(), "sil");
  EXPECT_EQ(spelled, std::vector<std::string>{"zorblat"});
  EXPECT_NE(testing::error_message([&] { phones_of_transcript("  ", dict); }).find("no words"), std::string::npos);
}

// A LibriSpeech-like folder (flac/ + text/) becomes wav/ links + phones/ that find_speech
// reads as the LJ Speech layout; a recording without its text is listed, not trained on.
TEST(Transcribe, AFolderOfReadSpeechBecomesTrainingSpeech) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  testing::TempDir dir;
  const fs::path in = dir.path() / "in", out = dir.path() / "out";
  fs::create_directories(in / "flac");
  fs::create_directories(in / "text");
  const fs::path libri = data / "librispeech";
  std::vector<fs::path> flacs;
  for (const auto& e : fs::directory_iterator(libri / "flac")) flacs.push_back(e.path());
  std::sort(flacs.begin(), flacs.end());
  for (int i = 0; i < 3; ++i) {
    fs::copy_file(flacs[static_cast<size_t>(i)], in / "flac" / flacs[static_cast<size_t>(i)].filename());
    if (i < 2) fs::copy_file(libri / "text" / (flacs[static_cast<size_t>(i)].stem().string() + ".txt"),
                             in / "text" / (flacs[static_cast<size_t>(i)].stem().string() + ".txt"));
  }
  const TranscribeReport r = transcribe_speech(in, out, words::read_dictionary(words::default_model_dir() / "cmudict-en-us.dict"));
  EXPECT_EQ(r.utterances, 2);
  EXPECT_EQ(r.without_text, std::vector<std::string>{flacs[2].stem().string()});
  const hmm::UtteranceFiles files = find_speech(out);
  ASSERT_EQ(files.size(), 2u);
  const std::vector<hmm::TrainingUtterance> u = hmm::load_utterances(files, 1);
  ASSERT_EQ(u.size(), 2u);
  EXPECT_GT(u[0].features.rows(), 100) << "the FLAC behind the .wav link decodes";
}
}  // namespace speechface::pipeline

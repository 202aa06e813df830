#include "hmm/phone_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>

#include "core/error.h"
#include "hmm/mmf.h"
#include "hmm/synthetic_test_data.h"
#include "testing.h"

namespace speechface::hmm {
namespace {

TEST(PhoneModel, TrainSaveLoadDecodesTheSame) {
  const HmmSet truth = testdata::true_models();
  auto data = testdata::corpus(truth, 20, 23);
  for (auto& u : data) u.segments.clear();
  RecipeOptions opt;
  opt.training.mixtures = 2;
  opt.training.iterations = 2;
  opt.lm_scales = {1.0, 3.0};
  opt.insertion_penalties = {-5.0, 0.0};
  const PhoneModel model = train_phone_model(data, opt);
  EXPECT_EQ(model.info["heldout_utterances"], 2);
  EXPECT_EQ(model.info["tuning"].size(), 4u);
  testing::TempDir dir;
  save_phone_model(dir.path() / "model", model);
  const PhoneModel back = load_phone_model(dir.path() / "model");
  EXPECT_EQ(format_mmf(back.hmms), format_mmf(model.hmms));
  EXPECT_EQ(back.decode.lm_scale, model.decode.lm_scale);
  EXPECT_EQ(back.decode.insertion_penalty, model.decode.insertion_penalty);
  const auto a = recognize_path(model.hmms, model.bigram, data[0].features, model.decode);
  const auto b = recognize_path(back.hmms, back.bigram, data[0].features, back.decode);
  EXPECT_EQ(a.frames, b.frames);
  // The synthetic phones are easy: recognition should match the transcript closely.
  EXPECT_GT(phone_accuracy(model.hmms, model.bigram, data, model.decode, 2), 90.0);
}

TEST(PhoneModel, RecipeStepsCountEveryProgressReport) {
  // The progress bar of `hmm train` is sized by recipe_steps: it must equal the reports.
  const HmmSet truth = testdata::true_models();
  for (const bool timed : {false, true}) {
    for (const std::size_t count : {std::size_t{6}, std::size_t{20}}) {
      auto data = testdata::corpus(truth, static_cast<int>(count), 5);
      if (!timed)
        for (auto& u : data) u.segments.clear();
      RecipeOptions opt;
      opt.training.mixtures = 3;
      opt.training.iterations = 1;
      opt.lm_scales = {3.0};
      opt.insertion_penalties = {0.0};
      int reports = 0;
      opt.training.progress = [&](const IterationReport&) { ++reports; };
      const int expected = recipe_steps(data, opt);
      train_phone_model(data, opt);
      EXPECT_EQ(reports, expected) << (timed ? "timed" : "flat") << ", " << count << " utterances";
    }
  }
}

TEST(PhoneModel, BrokenFolderNamesTheFile) {
  testing::TempDir dir;
  EXPECT_THROW(load_phone_model(dir.path() / "nothing"), Error);
  const HmmSet set = testdata::true_models();
  PhoneModel model{set, PhoneBigram::uniform(set.model_count()), {}, {}};
  save_phone_model(dir.path() / "m", model);
  std::ofstream(dir.path() / "m" / "phones.list") << "sil\na\nzz\n";
  try {
    load_phone_model(dir.path() / "m");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("phones.list:3:1: \"zz\" has no definition"), std::string::npos) << e.what();
  }
}

TEST(PhoneModel, ABigramListingAPhoneTwiceOrAPositiveLogProbIsRefused) {
  const HmmSet set = testdata::true_models();
  const PhoneBigram uniform = PhoneBigram::uniform(set.model_count());
  nlohmann::json j = uniform.to_json(set);
  ASSERT_GE(j["phones"].size(), 2u);
  nlohmann::json twice = j;
  twice["phones"][1] = twice["phones"][0];
  const std::string m = testing::error_message([&] { PhoneBigram::from_json(twice, set, "b.json"); });
  EXPECT_NE(m.find("b.json"), std::string::npos) << m;
  EXPECT_NE(m.find("twice (at index 0 and 1)"), std::string::npos) << m;
  nlohmann::json positive = j;
  positive["log_probs"][0][0] = 0.5;
  const std::string p = testing::error_message([&] { PhoneBigram::from_json(positive, set, "b.json"); });
  EXPECT_NE(p.find("expected a log-probability <= 0"), std::string::npos) << p;
  EXPECT_NO_THROW(PhoneBigram::from_json(j, set, "b.json"));
}

}  // namespace
}  // namespace speechface::hmm

namespace speechface::hmm {
namespace {

// The same phones "spoken by another voice": every state's means moved by `shift`.
HmmSet shifted(HmmSet set, double shift) {
  for (std::size_t s = 0; s < set.states().size(); ++s)
    for (Gaussian& g : set.state(static_cast<int>(s)).gmm.components) {
      g.mean.array() += shift;
      g.update_gconst();
    }
  return set;
}

PhoneModel phone_model_of(const HmmSet& set) { return PhoneModel{set, PhoneBigram::uniform(set.model_count()), {}, {}}; }

TEST(ManyVoices, EachVoiceGoesToTheModelThatHearsItBetter) {
  const HmmSet own_voice = testdata::true_models(), other_voice = shifted(own_voice, 2.5);
  const PhoneModel own = phone_model_of(own_voice);
  const std::optional<PhoneModel> many = phone_model_of(other_voice);
  const std::vector<std::string> phones{"sil", "a", "b", "c", "d", "sil"};
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::MatrixXf mine = testdata::draw(own_voice, phones, seed).utterance.features;
    const Eigen::MatrixXf theirs = testdata::draw(other_voice, phones, seed).utterance.features;
    EXPECT_EQ(&hearing_model(own, many, mine), &own);
    EXPECT_EQ(&hearing_model(own, many, theirs), &*many);
    EXPECT_GT(heard_log_likelihood(*many, theirs), heard_log_likelihood(own, theirs) + 1.0);
  }
  EXPECT_EQ(&hearing_model(own, std::nullopt, testdata::draw(other_voice, phones, 9).utterance.features), &own);
}

TEST(ManyVoices, AFolderWithOtherPhonesIsRefusedNamingIt) {
  testing::TempDir dir;
  const HmmSet set = testdata::true_models();
  save_phone_model(dir.path() / "m", phone_model_of(set));
  EXPECT_FALSE(load_many_voices(dir.path() / "m", load_phone_model(dir.path() / "m")).has_value());
  save_phone_model(dir.path() / "m" / kManyVoicesFolder, phone_model_of(shifted(set, 1.0)));
  EXPECT_TRUE(load_many_voices(dir.path() / "m", load_phone_model(dir.path() / "m")).has_value());
  // One phone fewer: the tables would find no state for it.
  HmmSet fewer(set.dimension());
  for (int m = 0; m + 1 < set.model_count(); ++m) {
    HmmModel copy = set.model(m);
    for (int& s : copy.states) s = fewer.add_state(set.states()[static_cast<std::size_t>(s)]);
    copy.transition = fewer.add_transition(set.transitions()[static_cast<std::size_t>(copy.transition)]);
    fewer.add_model(copy);
  }
  save_phone_model(dir.path() / "m" / kManyVoicesFolder, phone_model_of(fewer));
  const std::string message =
      testing::error_message([&] { load_many_voices(dir.path() / "m", load_phone_model(dir.path() / "m")); });
  EXPECT_NE(message.find(kManyVoicesFolder), std::string::npos) << message;
  EXPECT_NE(message.find("4 phone models where the folder's own HMMs have 5"), std::string::npos) << message;
}

}  // namespace
}  // namespace speechface::hmm

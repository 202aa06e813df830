// Tests of the corpus generator: the real espeak-ng, the real articulatory model, the
// real files it writes, read back with the corpus module's own readers.
#include "corpus/generate.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "corpus/corpus.h"
#include "corpus/corpus_check.h"
#include "testing.h"

namespace speechface::corpus {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> read_list(const fs::path& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

struct Label {
  double start, end;  // seconds
  std::string phone;
};

std::vector<Label> read_lab(const fs::path& path) {
  std::vector<Label> out;
  std::ifstream in(path);
  long long a = 0, b = 0;
  std::string phone;
  while (in >> a >> b >> phone) out.push_back({static_cast<double>(a) * 1e-7, static_cast<double>(b) * 1e-7, phone});
  return out;
}

double wav_seconds(const fs::path& path, int* rate = nullptr) {
  SF_INFO info{};
  SNDFILE* sf = sf_open(path.c_str(), SFM_READ, &info);
  EXPECT_NE(sf, nullptr) << path;
  if (sf == nullptr) return 0;
  sf_close(sf);
  if (rate) *rate = info.samplerate;
  return static_cast<double>(info.frames) / info.samplerate;
}

Eigen::Vector3d marker(const markers::MarkerData& m, int frame, const std::string& name) {
  return m.at(frame, m.marker_index(name));
}
double lip_distance(const markers::MarkerData& m, int frame) {
  return (marker(m, frame, "lip_upper") - marker(m, frame, "lip_lower")).norm();
}
// Chin to head band: a distance, so the rigid head motion does not change it.
double chin_to_head(const markers::MarkerData& m, int frame) {
  return (marker(m, frame, "cheek_3") - marker(m, frame, "head_1")).norm();
}
int frame_at(const markers::MarkerData& m, double t) {
  return std::clamp(static_cast<int>(std::lround(t * m.rate)), 0, m.frames - 1);
}

// One small corpus per language, made once for the tests that only read it.
const fs::path& small_corpus(Language language) {
  static std::map<Language, std::unique_ptr<testing::TempDir>> dirs;
  auto& dir = dirs[language];
  if (!dir) {
    dir = std::make_unique<testing::TempDir>();
    CorpusMakeOptions o;
    o.language = language;
    o.out = dir->path() / "corpus";
    o.train = 14;
    o.test = 6;
    o.seed = 7;
    make_corpus(o);
  }
  return dirs[language]->path();
}
fs::path corpus_dir(Language language) { return small_corpus(language) / "corpus"; }

std::vector<std::string> utterances(const fs::path& corpus) {
  std::vector<std::string> all = read_list(corpus / "train.list");
  for (const std::string& u : read_list(corpus / "test.list")) all.push_back(u);
  return all;
}

class GeneratedCorpus : public ::testing::TestWithParam<Language> {};

TEST_P(GeneratedCorpus, HasTheCorpusFolderLayout) {
  const fs::path c = corpus_dir(GetParam());
  EXPECT_TRUE(fs::is_regular_file(c / "corpus.toml"));
  EXPECT_EQ(read_list(c / "train.list").size(), 14u);
  EXPECT_EQ(read_list(c / "test.list").size(), 6u);
  for (const std::string& u : utterances(c)) {
    EXPECT_TRUE(fs::is_regular_file(c / "wav" / (u + ".wav"))) << u;
    EXPECT_TRUE(fs::is_regular_file(c / "lab" / (u + ".lab"))) << u;
    EXPECT_TRUE(fs::is_regular_file(c / "markers" / (u + ".trc"))) << u;
  }
  const std::string toml = read_bytes(c / "corpus.toml");
  EXPECT_NE(toml.find("language = \"" + language_code(GetParam()) + "\""), std::string::npos) << toml;
  EXPECT_NE(toml.find("\"forehead_2\"]"), std::string::npos) << toml;
}

TEST_P(GeneratedCorpus, LoadsAndPassesCorpusCheck) {
  const Corpus corpus = load_corpus(corpus_dir(GetParam()));
  EXPECT_EQ(corpus.language, language_code(GetParam()));
  EXPECT_EQ(corpus.face_markers, face_marker_names());
  EXPECT_EQ(corpus.head_markers, head_marker_names());
  EXPECT_EQ(corpus.train.size(), 14u);
  const CheckReport report = check_corpus(corpus);
  EXPECT_TRUE(report.ok()) << report.to_text();
  // A 20-word corpus may leave a test phone out of its training words; nothing else.
  for (const std::string& w : report.warnings)
    EXPECT_NE(w.find("never occurs in the training labels"), std::string::npos) << w;
  // Head stabilisation leaves the face, whose rigid motion the generator added, with
  // the head band fixed: its markers stay within the noise of their mean position.
  const markers::MarkerData m = load_stabilised_markers(corpus, corpus.train[0]);
  const int head = m.marker_index("head_1");
  ASSERT_GE(head, 0);
  for (int f = 0; f < m.frames; ++f)
    EXPECT_LT((m.at(f, head) - m.at(0, head)).norm(), 1.0) << "frame " << f;
}

TEST_P(GeneratedCorpus, LabelsAudioAndMarkersHaveTheSameDuration) {
  const fs::path c = corpus_dir(GetParam());
  for (const std::string& u : utterances(c)) {
    int rate = 0;
    const double audio = wav_seconds(c / "wav" / (u + ".wav"), &rate);
    EXPECT_EQ(rate, 16000);
    const std::vector<Label> labels = read_lab(c / "lab" / (u + ".lab"));
    ASSERT_GE(labels.size(), 3u) << u;
    EXPECT_EQ(labels.front().phone, "sil");
    EXPECT_EQ(labels.back().phone, "sil");
    EXPECT_EQ(labels.front().start, 0.0);
    EXPECT_NEAR(labels.back().end, audio, 0.01) << u;
    for (size_t i = 1; i < labels.size(); ++i) {
      EXPECT_EQ(labels[i].start, labels[i - 1].end) << u << " label " << i;
      EXPECT_LT(labels[i].start, labels[i].end) << u << " label " << i;
    }
    EXPECT_GE(labels.front().end, 0.3) << u << ": the leading silence must hold the base face";
    const markers::MarkerData m = markers::read_markers(c / "markers" / (u + ".trc"));
    EXPECT_EQ(m.rate, 100.0);
    EXPECT_EQ(m.marker_count(), 18);
    EXPECT_NEAR(m.duration(), audio, 0.01) << u;
  }
}

TEST_P(GeneratedCorpus, EveryLabelIsInThePhoneSet) {
  const fs::path c = corpus_dir(GetParam());
  const auto& set = phone_set(GetParam());
  for (const std::string& u : utterances(c))
    for (const Label& l : read_lab(c / "lab" / (u + ".lab")))
      EXPECT_NE(std::find(set.begin(), set.end(), l.phone), set.end()) << u << ": " << l.phone;
}

TEST_P(GeneratedCorpus, BilabialsCloseTheLipsAtTheirCentre) {
  const fs::path c = corpus_dir(GetParam());
  const std::set<std::string> bilabials = {"P", "B", "M", "p", "b", "m", "py", "by", "my"};
  int checked = 0;
  for (const std::string& u : utterances(c)) {
    const markers::MarkerData m = markers::read_markers(c / "markers" / (u + ".trc"));
    for (const Label& l : read_lab(c / "lab" / (u + ".lab"))) {
      if (!bilabials.count(l.phone)) continue;
      const int f = frame_at(m, 0.5 * (l.start + l.end));
      EXPECT_LT(lip_distance(m, f), 1.0) << u << " " << l.phone << " at " << l.start;
      ++checked;
    }
  }
  EXPECT_GE(checked, 3) << "the small corpus should hold several bilabials";
}

TEST_P(GeneratedCorpus, VowelsOpenTheJawMoreThanConsonants) {
  const fs::path c = corpus_dir(GetParam());
  const std::set<std::string> vowels = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY",
                                        "IH", "IY", "OW", "OY", "UH", "UW", "a",  "i",  "u",
                                        "e",  "o",  "a:", "i:", "u:", "e:", "o:"};
  double vowel_sum = 0, consonant_sum = 0;
  int vowel_n = 0, consonant_n = 0;
  for (const std::string& u : utterances(c)) {
    const markers::MarkerData m = markers::read_markers(c / "markers" / (u + ".trc"));
    const double rest = chin_to_head(m, 5);  // inside the leading silence
    for (const Label& l : read_lab(c / "lab" / (u + ".lab"))) {
      if (l.phone == "sil" || l.phone == "sp") continue;
      const double opening = chin_to_head(m, frame_at(m, 0.5 * (l.start + l.end))) - rest;
      if (vowels.count(l.phone)) {
        vowel_sum += opening;
        ++vowel_n;
      } else {
        consonant_sum += opening;
        ++consonant_n;
      }
    }
  }
  ASSERT_GT(vowel_n, 10);
  ASSERT_GT(consonant_n, 10);
  const double vowel_mean = vowel_sum / vowel_n, consonant_mean = consonant_sum / consonant_n;
  EXPECT_GT(vowel_mean, consonant_mean + 1.0) << "chin opening: vowels " << vowel_mean
                                               << " mm, consonants " << consonant_mean << " mm";
}

TEST_P(GeneratedCorpus, TheLeadingSilenceHasAClosedMouth) {
  const fs::path c = corpus_dir(GetParam());
  for (const std::string& u : utterances(c)) {
    const markers::MarkerData m = markers::read_markers(c / "markers" / (u + ".trc"));
    const std::vector<Label> labels = read_lab(c / "lab" / (u + ".lab"));
    // The first 300 ms: the generator's silence, before any anticipation of speech.
    const int last = frame_at(m, std::min(0.3, labels.front().end - 0.1));
    const double rest = chin_to_head(m, 0);
    for (int f = 0; f <= last; ++f) {
      EXPECT_LT(lip_distance(m, f), 1.0) << u << " frame " << f;
      EXPECT_NEAR(chin_to_head(m, f), rest, 0.6) << u << " frame " << f;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Languages, GeneratedCorpus, ::testing::Values(Language::english, Language::japanese),
                         [](const auto& test_info) { return language_code(test_info.param); });

TEST(CorpusMake, IsDeterministicPerSeed) {
  testing::TempDir dir;
  auto make = [&](const std::string& name, uint64_t seed) {
    CorpusMakeOptions o;
    o.language = Language::english;
    o.out = dir.path() / name;
    o.train = 3;
    o.test = 2;
    o.seed = seed;
    make_corpus(o);
    return o.out;
  };
  const fs::path a = make("a", 11), b = make("b", 11), other = make("c", 12);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    EXPECT_EQ(read_bytes(entry.path()), read_bytes(b / rel)) << rel;
    ++files;
  }
  EXPECT_EQ(files, 3 + 5 * 3);
  // Another seed is another speaker: other audio and other motion.
  EXPECT_NE(read_bytes(a / "wav" / "tr001_pea.wav"), read_bytes(other / "wav" / "tr001_pea.wav"));
  EXPECT_NE(read_bytes(a / "markers" / "tr001_pea.trc"), read_bytes(other / "markers" / "tr001_pea.trc"));
}

TEST(CorpusMake, RefusesWhatItCannotDo) {
  testing::TempDir dir;
  CorpusMakeOptions o;
  o.out = dir.path() / "c";
  o.train = 10'000;
  try {
    make_corpus(o);
    FAIL() << "10000 training words accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("training list has only"), std::string::npos) << e.what();
  }
  fs::create_directories(o.out);
  std::ofstream(o.out / "keep.txt") << "user data";
  o.train = 1;
  o.test = 1;
  try {
    make_corpus(o);
    FAIL() << "wrote into a non-empty folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out / "corpus.toml"));
  o.force = true;
  make_corpus(o);
  EXPECT_TRUE(fs::exists(o.out / "corpus.toml"));
  EXPECT_THROW(parse_language("de"), Error);
}

TEST(CorpusMake, SentencesMakeACorpusWithPausesLabelled) {
  testing::TempDir dir;
  for (Language language : {Language::english, Language::japanese}) {
    CorpusMakeOptions o;
    o.language = language;
    o.out = dir.path() / language_code(language);
    o.train = 2;
    o.test = 1;
    o.sentences = true;
    make_corpus(o);
    const std::vector<std::string> train = read_list(o.out / "train.list");
    ASSERT_EQ(train.size(), 2u);
    const std::vector<Label> labels = read_lab(o.out / "lab" / (train[0] + ".lab"));
    EXPECT_GT(labels.size(), 15u) << "a sentence has many phones";
  }
}

// Coarticulation, on the model itself (no noise, no head motion): the same phone in two
// contexts, before and after, gives different marker positions at its centre.
markers::MarkerData animate(const std::vector<std::string>& phones, const std::vector<double>& durations,
                            CoarticulationModel model) {
  std::vector<TimedPhone> timed;
  int64_t t = 0;
  for (size_t i = 0; i < phones.size(); ++i) {
    const auto d = static_cast<int64_t>(durations[i] * 16000);
    timed.push_back({phones[i], t, t + d});
    t += d;
  }
  return animate_face(Language::english, timed, 16000, t, average_speaker_face(), 1,
                      {.noise_limit_mm = 0, .head_motion = false, .model = model});
}

// Both coarticulation models must show what coarticulation is; each test runs on both.
constexpr CoarticulationModel kModels[] = {CoarticulationModel::cohen_massaro, CoarticulationModel::ohman};

TEST(ArticulatoryModel, CoarticulatesWithTheFollowingPhone) {
  for (CoarticulationModel model : kModels) {
    SCOPED_TRACE(model_name(model));
    // /k/ (0.65 - 0.73 s) before /i/ has spread corners, before /u/ rounded, protruded lips.
    const markers::MarkerData aki = animate({"sil", "AH", "K", "IY", "sil"}, {0.5, 0.15, 0.08, 0.2, 0.3}, model);
    const markers::MarkerData aku = animate({"sil", "AH", "K", "UW", "sil"}, {0.5, 0.15, 0.08, 0.2, 0.3}, model);
    const int f = 69;
    EXPECT_GT(marker(aki, f, "lip_corner").x() - marker(aku, f, "lip_corner").x(), 2.0) << "corner of /k/";
    EXPECT_GT(marker(aku, f, "lip_upper").z() - marker(aki, f, "lip_upper").z(), 1.0) << "protrusion of /k/";
  }
}

TEST(ArticulatoryModel, CoarticulatesWithThePrecedingPhone) {
  for (CoarticulationModel model : kModels) {
    SCOPED_TRACE(model_name(model));
    // /k/ (0.70 - 0.78 s) after /i/ vs after /u/, the same /a/ after it.
    const markers::MarkerData ika = animate({"sil", "IY", "K", "AH", "sil"}, {0.5, 0.2, 0.08, 0.15, 0.3}, model);
    const markers::MarkerData uka = animate({"sil", "UW", "K", "AH", "sil"}, {0.5, 0.2, 0.08, 0.15, 0.3}, model);
    const int f = 74;
    EXPECT_GT(marker(ika, f, "lip_corner").x() - marker(uka, f, "lip_corner").x(), 1.0) << "corner of /k/";
    // Context shows less where the phone itself rules: the lips of /b/ close in both.
    const markers::MarkerData iba = animate({"sil", "IY", "B", "AH", "sil"}, {0.5, 0.2, 0.08, 0.15, 0.3}, model);
    const markers::MarkerData uba = animate({"sil", "UW", "B", "AH", "sil"}, {0.5, 0.2, 0.08, 0.15, 0.3}, model);
    EXPECT_LT(lip_distance(iba, f), 0.5);
    EXPECT_LT(lip_distance(uba, f), 0.5);
  }
}

TEST(ArticulatoryModel, BilabialClosesEvenBetweenOpenVowels) {
  for (CoarticulationModel model : kModels) {
    SCOPED_TRACE(model_name(model));
    const markers::MarkerData m = animate({"sil", "AA", "B", "AA", "sil"}, {0.5, 0.15, 0.06, 0.15, 0.3}, model);
    EXPECT_LT(lip_distance(m, 68), 0.5) << "centre of /b/ in /aba/";
    EXPECT_GT(lip_distance(m, 57), 8.0) << "centre of the first /a/";
    EXPECT_LT(lip_distance(m, 20), 0.5) << "the closed mouth of the silence";
  }
}

TEST(ArticulatoryModel, TheModelsDiffer) {
  // The same phones through the two models: both plausible, not the same motion. Ohman's
  // carrier interpolates the lips through an unspecified /h/ ("ahu": rounding already
  // under way in the /h/), and its second-order articulators cannot jump.
  const std::vector<std::string> phones = {"sil", "AA", "HH", "UW", "sil"};
  const std::vector<double> durations = {0.5, 0.15, 0.08, 0.2, 0.3};
  const markers::MarkerData dominance = animate(phones, durations, CoarticulationModel::cohen_massaro);
  const markers::MarkerData ohman = animate(phones, durations, CoarticulationModel::ohman);
  double largest = 0;
  for (int f = 0; f < dominance.frames; ++f)
    largest = std::max(largest, (marker(dominance, f, "lip_corner") - marker(ohman, f, "lip_corner")).norm());
  EXPECT_GT(largest, 0.5) << "two theories, two motions";
  // Frame-to-frame speed of the lower lip stays below what lips do (about 200 mm/s).
  for (int f = 1; f < ohman.frames; ++f)
    EXPECT_LT((marker(ohman, f, "lip_lower") - marker(ohman, f - 1, "lip_lower")).norm(), 2.5) << "frame " << f;
  EXPECT_EQ(coarticulation_model("ohman"), CoarticulationModel::ohman);
  EXPECT_THROW(coarticulation_model("massaro"), Error);
}

TEST(ArticulatoryModel, TokensOfAWordVaryButClosuresStayShut) {
  // Two tokens of /aba/ under --variation speech: the vowel's opening differs from token to
  // token by about the published spread, the /b/ still closes, and no variation is the
  // deterministic model (the same bytes as before the option existed).
  std::vector<TimedPhone> timed;
  int64_t t = 0;
  for (const auto& [phone, seconds] : std::vector<std::pair<std::string, double>>{
           {"sil", 0.5}, {"AA", 0.15}, {"B", 0.06}, {"AA", 0.15}, {"sil", 0.3}}) {
    const auto d = static_cast<int64_t>(seconds * 16000);
    timed.push_back({phone, t, t + d});
    t += d;
  }
  AnimationOptions still{.noise_limit_mm = 0, .head_motion = false};
  AnimationOptions varied = still;
  varied.variation = speech_variation("speech").tokens;
  const markers::MarkerData plain = animate_face(Language::english, timed, 16000, t, average_speaker_face(), 1, still);
  EXPECT_EQ(animate_face(Language::english, timed, 16000, t, average_speaker_face(), 1, still).positions, plain.positions);
  std::vector<double> vowel_openings;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const markers::MarkerData m = animate_face(Language::english, timed, 16000, t, average_speaker_face(), seed, varied);
    EXPECT_LT(lip_distance(m, 68), 1.0) << "the /b/ of token " << seed;
    vowel_openings.push_back(lip_distance(m, 57));
  }
  double mean = 0, var = 0;
  for (double v : vowel_openings) mean += v / static_cast<double>(vowel_openings.size());
  for (double v : vowel_openings) var += (v - mean) * (v - mean) / static_cast<double>(vowel_openings.size() - 1);
  EXPECT_GT(std::sqrt(var), 0.4) << "tokens should differ";
  EXPECT_LT(std::sqrt(var), 3.0) << "but not beyond what speakers do";
  EXPECT_NEAR(mean, lip_distance(plain, 57), 2.0);
  EXPECT_THROW(speech_variation("wild"), Error);
}

TEST(ArticulatoryModel, SpeakersDiffer) {
  const SpeakerFace a = make_speaker_face(1), b = make_speaker_face(2);
  ASSERT_EQ(a.rest.size(), 18u);
  EXPECT_GT((a.rest[7] - b.rest[7]).norm(), 0.1);
  EXPECT_EQ((make_speaker_face(1).rest[7] - a.rest[7]).norm(), 0.0);
}

// Japanese context rules: espeak's events -> the ATR-style phonemes.
std::vector<std::string> japanese(const std::vector<std::string>& names) {
  std::vector<EspeakPhoneme> events;
  for (size_t i = 0; i < names.size(); ++i) events.push_back({names[i], static_cast<int64_t>(100 * i)});
  events.push_back({"_", static_cast<int64_t>(100 * names.size())});
  std::vector<std::string> out;
  for (const TimedPhone& p : phones_from_espeak(Language::japanese, events, "test")) out.push_back(p.phone);
  return out;
}

TEST(JapanesePhones, PalatalGeminateMoraicNasalAndLongVowel) {
  using V = std::vector<std::string>;
  EXPECT_EQ(japanese({"k", "_j", "a", "k", "u"}), (V{"ky", "a", "k", "u"}));
  EXPECT_EQ(japanese({"i", "h", "p", "a", "i"}), (V{"i", "q", "p", "a", "i"}));
  EXPECT_EQ(japanese({"g", "a", "k", "k", "o", "u"}), (V{"g", "a", "q", "k", "o:"}));
  // A word boundary keeps o + u apart (..."to" "umi"...).
  EXPECT_EQ(japanese({"t", "o", kWordBoundary, "u", "m", "i"}), (V{"t", "o", "u", "m", "i"}));
  EXPECT_EQ(japanese({"s", "e", "u~", "s", "e", "i"}), (V{"s", "e", "N", "s", "e", "i"}));
  EXPECT_EQ(japanese({"s", "a", "m", "m", "a"}), (V{"s", "a", "N", "m", "a"}));
  EXPECT_EQ(japanese({"n", "_j", "u", "u"}), (V{"ny", "u:"}));
  EXPECT_EQ(japanese({"C", "i", "t", "o"}), (V{"h", "i", "t", "o"}));
  EXPECT_EQ(japanese({"h", "o", "N\\", "_:"}), (V{"h", "o", "N"}));
  EXPECT_THROW(japanese({"a", "Q"}), Error);
}

TEST(EnglishPhones, SplitsTwoPhoneMnemonicsAndMapsPauses) {
  const std::vector<EspeakPhoneme> events = {{"tS", 0}, {"e@", 100}, {"_:", 300}, {"b", 400}, {"_", 500}};
  const std::vector<TimedPhone> p = phones_from_espeak(Language::english, events, "chair, b");
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].phone, "CH");
  EXPECT_EQ(p[1].phone, "EH");
  EXPECT_EQ(p[1].end, 200);
  EXPECT_EQ(p[2].phone, "R");
  EXPECT_EQ(p[3].phone, "sp");
  EXPECT_EQ(p[4].phone, "B");
  EXPECT_EQ(p[4].end, 500);
}

// espeak-ng gives a clause-final "l" after a vowel no time of its own ("well": l and the
// pause start on the same sample); it is said, so it takes the vowel's last third, not
// nothing (a script "... of a well" lost its L and the script check refused its recording).
TEST(EnglishPhones, APhonemeEspeakGivesNoTimeTakesTheLastThirdOfTheOneBefore) {
  const std::vector<EspeakPhoneme> events = {{"w", 0}, {"E", 90}, {"l", 390}, {"_:", 390}, {"_", 400}};
  const std::vector<TimedPhone> p = phones_from_espeak(Language::english, events, "well");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1].phone, "EH");
  EXPECT_EQ(p[1].end, 290);
  EXPECT_EQ(p[2].phone, "L");
  EXPECT_EQ(p[2].start, 290);
  EXPECT_EQ(p[2].end, 390);
  // The same from espeak-ng itself.
  EspeakVoice voice;
  voice.name = "en-us";
  std::vector<std::string> said;
  for (const TimedPhone& t : phones_from_espeak(Language::english, synthesize_with_espeak("tell", voice).phonemes, "tell"))
    said.push_back(t.phone);
  EXPECT_EQ(said, (std::vector<std::string>{"T", "EH", "L"}));
}

TEST(HtkLabels, Use100NanosecondUnits) {
  EXPECT_EQ(htk_labels({{"sil", 0, 8000}, {"a", 8000, 8160}}, 16000), "0 5000000 sil\n5000000 5100000 a\n");
}

// The committed lists: sizes, disjoint sets, and every phone spoken several times.
class WordLists : public ::testing::TestWithParam<Language> {};

TEST_P(WordLists, AreLargeDisjointAndCoverEveryPhone) {
  const Language language = GetParam();
  const PromptList& words = word_prompts(language);
  EXPECT_GE(words.train.size(), 216u);
  EXPECT_GE(words.test.size(), 100u);
  std::set<std::string> seen;
  for (const auto* set : {&words.train, &words.test})
    for (const Prompt& p : *set) {
      EXPECT_TRUE(seen.insert(p.text).second) << "listed twice: " << p.text;
      EXPECT_FALSE(p.name.empty()) << p.text;
    }
  const SyntheticSpeaker speaker = make_synthetic_speaker(language, 1);
  std::map<std::string, int> train_count, test_count;
  for (const Prompt& p : words.train)
    for (const TimedPhone& t : phones_from_espeak(language, synthesize_with_espeak(p.text, speaker.voice).phonemes, p.text))
      ++train_count[t.phone];
  for (const Prompt& p : words.test)
    for (const TimedPhone& t : phones_from_espeak(language, synthesize_with_espeak(p.text, speaker.voice).phonemes, p.text))
      ++test_count[t.phone];
  // Phones a word list cannot be expected to hold: pauses; Japanese /dy/ (loan words
  // only); /a: i: e:/, which espeak-ng speaks as one lengthened short vowel (so they are
  // labelled short) unless it emits two equal vowels.
  const std::set<std::string> optional = {"sil", "sp", "dy", "a:", "i:", "e:"};
  for (const std::string& phone : phone_set(language)) {
    if (optional.count(phone)) continue;
    EXPECT_GE(train_count[phone], 3) << "training words with /" << phone << "/";
    EXPECT_GE(test_count[phone], 1) << "test words with /" << phone << "/";
  }
}

TEST_P(WordLists, EverySentenceIsSpoken) {
  const PromptList& sentences = sentence_prompts(GetParam());
  EXPECT_GE(sentences.train.size(), 18u);
  EXPECT_GE(sentences.test.size(), 9u);
  const SyntheticSpeaker speaker = make_synthetic_speaker(GetParam(), 3);
  for (const auto* set : {&sentences.train, &sentences.test})
    for (const Prompt& p : *set)
      EXPECT_NO_THROW(phones_from_espeak(GetParam(), synthesize_with_espeak(p.text, speaker.voice).phonemes, p.text))
          << p.text;
}

INSTANTIATE_TEST_SUITE_P(Languages, WordLists, ::testing::Values(Language::english, Language::japanese),
                         [](const auto& test_info) { return language_code(test_info.param); });

}  // namespace
}  // namespace speechface::corpus

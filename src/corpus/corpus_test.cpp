#include "corpus/corpus.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <Eigen/Geometry>
#include <fstream>

#include "core/error.h"
#include "markers/c3d.h"
#include "corpus/corpus_check.h"
#include "markers/markers.h"
#include "testing.h"

namespace speechface::corpus {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kFace = {"lip_upper", "lip_lower", "lip_corner"};
const std::vector<std::string> kHead = {"head_1", "head_2", "head_3", "head_4"};

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

void write_wav(const fs::path& path, double seconds, int rate = 16000) {
  fs::create_directories(path.parent_path());
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
  std::vector<short> samples(static_cast<size_t>(seconds * rate), 0);
  sf_write_short(file, samples.data(), static_cast<sf_count_t>(samples.size()));
  sf_close(file);
}

markers::MarkerData face_markers(int frames, double rate = 100) {
  markers::MarkerData data;
  data.labels = kFace;
  data.labels.insert(data.labels.end(), kHead.begin(), kHead.end());
  data.labels.push_back("extra");  // files may carry markers the corpus does not use
  data.rate = rate;
  data.resize(frames);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < data.marker_count(); ++m) data.at(f, m) = {10.0 * m, 5.0 + 0.01 * f + 7.0 * (m % 3), -3.0 * m + 2.0 * (m % 2)};
  return data;
}

// A well-formed corpus: 1 s utterances, labels to the end, 100 Hz markers.
void make_corpus(const fs::path& dir, int train, int test) {
  write_text(dir / "corpus.toml",
             "name = \"tiny\"\nlanguage = \"en\"\nunits = \"mm\"\n"
             "face_markers = [\"lip_upper\", \"lip_lower\", \"lip_corner\"]\n"
             "head_markers = [\"head_1\", \"head_2\", \"head_3\", \"head_4\"]\n"
             "silence_phones = [\"sil\", \"sp\"]\n");
  std::string train_list, test_list;
  for (int i = 0; i < train + test; ++i) {
    const std::string utt = "utt" + std::to_string(i);
    (i < train ? train_list : test_list) += utt + "\n";
    write_wav(dir / "wav" / (utt + ".wav"), 1.0);
    write_text(dir / "lab" / (utt + ".lab"), "0 2000000 sil\n2000000 7000000 a\n7000000 10000000 sil\n");
    markers::write_trc(dir / "markers" / (utt + ".trc"), face_markers(100));
  }
  write_text(dir / "train.list", "# closed set\n" + train_list);
  write_text(dir / "test.list", test_list);
}

std::string load_error(const fs::path& dir) {
  try {
    load_corpus(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool mentions(const std::vector<std::string>& messages, const std::string& part) {
  for (const std::string& m : messages)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

TEST(Corpus, LoadsTheFolder) {
  testing::TempDir dir;
  make_corpus(dir.path(), 3, 2);
  const Corpus corpus = load_corpus(dir.path());
  EXPECT_EQ(corpus.name, "tiny");
  EXPECT_EQ(corpus.language, "en");
  EXPECT_EQ(corpus.face_markers, kFace);
  EXPECT_EQ(corpus.head_markers, kHead);
  EXPECT_EQ(corpus.base_face, "leading-silence");
  EXPECT_EQ(corpus.train, (std::vector<std::string>{"utt0", "utt1", "utt2"}));
  EXPECT_EQ(corpus.test, (std::vector<std::string>{"utt3", "utt4"}));
  EXPECT_EQ(corpus.wav("utt1"), dir.path() / "wav" / "utt1.wav");
  EXPECT_EQ(corpus.markers("utt1"), dir.path() / "markers" / "utt1.trc");
}

TEST(Corpus, FindsTextGridAndC3dAlternatives) {
  testing::TempDir dir;
  make_corpus(dir.path(), 1, 0);
  fs::rename(dir.path() / "lab" / "utt0.lab", dir.path() / "lab" / "utt0.TextGrid");
  fs::remove(dir.path() / "markers" / "utt0.trc");
  markers::write_c3d(dir.path() / "markers" / "utt0.c3d", face_markers(100));
  const Corpus corpus = load_corpus(dir.path());
  EXPECT_EQ(corpus.lab("utt0").extension(), ".TextGrid");
  EXPECT_EQ(corpus.markers("utt0").extension(), ".c3d");
}

TEST(Corpus, TomlErrorsNameTheLineAndColumn) {
  testing::TempDir dir;
  make_corpus(dir.path(), 1, 0);
  write_text(dir.path() / "corpus.toml",
             "name = \"tiny\"\nlanguage = \"en\"\nface_markers = [\"a\"]\nhead_markers = [\"b\", \"c\", \"d\"]\n"
             "  frame_rate = 100\n");
  EXPECT_NE(load_error(dir.path()).find("corpus.toml:5:3: unknown key 'frame_rate'"), std::string::npos)
      << load_error(dir.path());
  write_text(dir.path() / "corpus.toml", "name = \"tiny\"\nlanguage = en\n");
  EXPECT_NE(load_error(dir.path()).find("corpus.toml:2:"), std::string::npos) << load_error(dir.path());
  write_text(dir.path() / "corpus.toml",
             "name = \"tiny\"\nlanguage = \"en\"\nface_markers = [\"a\"]\nhead_markers = [\"b\", 3, \"d\"]\n");
  EXPECT_NE(load_error(dir.path()).find("corpus.toml:4:22: head_markers element: expected a string"),
            std::string::npos)
      << load_error(dir.path());
  write_text(dir.path() / "corpus.toml", "name = \"tiny\"\nface_markers = [\"a\"]\nhead_markers = [\"b\", \"c\", \"d\"]\n");
  EXPECT_NE(load_error(dir.path()).find("missing key 'language'"), std::string::npos) << load_error(dir.path());
  // A typo gets the key it was meant to be, as scene files do.
  write_text(dir.path() / "corpus.toml",
             "name = \"tiny\"\nlanguage = \"en\"\nface_markers = [\"a\"]\nhead_markers = [\"b\", \"c\", \"d\"]\n"
             "silence_phone = [\"sil\"]\n");
  EXPECT_NE(load_error(dir.path()).find("(did you mean 'silence_phones'?)"), std::string::npos) << load_error(dir.path());
}

TEST(Corpus, ListErrorsNameTheListAndLine) {
  testing::TempDir dir;
  make_corpus(dir.path(), 2, 1);
  fs::remove(dir.path() / "wav" / "utt1.wav");
  EXPECT_NE(load_error(dir.path()).find("train.list:3: utterance 'utt1' has no audio wav/utt1.wav"), std::string::npos)
      << load_error(dir.path());
  make_corpus(dir.path(), 2, 1);
  fs::remove(dir.path() / "markers" / "utt2.trc");
  EXPECT_NE(load_error(dir.path()).find("test.list:1: utterance 'utt2' has no markers"), std::string::npos)
      << load_error(dir.path());
}

TEST(Corpus, LoadsStabilisedMarkersOfTheCorpusOnly) {
  testing::TempDir dir;
  make_corpus(dir.path(), 1, 0);
  markers::MarkerData moving = face_markers(100);
  for (int f = 0; f < moving.frames; ++f) {
    const Eigen::Isometry3d head(Eigen::Translation3d(0.2 * f, -0.1 * f, 0) *
                                 Eigen::AngleAxisd(0.002 * f, Eigen::Vector3d::UnitY()));
    for (int m = 0; m < moving.marker_count(); ++m) moving.at(f, m) = head * moving.at(f, m);
  }
  moving.at(50, 0) = markers::gap_position();  // short: interpolated
  markers::write_trc(dir.path() / "markers" / "utt0.trc", moving);
  const markers::MarkerData data = load_stabilised_markers(load_corpus(dir.path()), "utt0");
  std::vector<std::string> expected = kFace;
  expected.insert(expected.end(), kHead.begin(), kHead.end());
  EXPECT_EQ(data.labels, expected);  // "extra" left out
  EXPECT_TRUE(data.valid(50, 0));
  // The head no longer moves: every head marker stays where it is in frame 0.
  double drift = 0;
  for (int f = 0; f < data.frames; ++f)
    for (int h = 3; h < 7; ++h) drift = std::max(drift, (data.at(f, h) - data.at(0, h)).norm());
  EXPECT_LT(drift, 1e-6);
}

TEST(CorpusCheck, PassesAWellFormedCorpus) {
  testing::TempDir dir;
  make_corpus(dir.path(), 3, 2);
  const CheckReport report = check_corpus(load_corpus(dir.path()));
  EXPECT_TRUE(report.ok()) << report.to_text();
  EXPECT_TRUE(report.warnings.empty()) << report.to_text();
  EXPECT_EQ(report.train, 3);
  EXPECT_EQ(report.test, 2);
  EXPECT_EQ(report.training_phones, (std::vector<std::string>{"a", "sil"}));
  const nlohmann::json j = report.to_json();
  EXPECT_EQ(j["marker_rates"], nlohmann::json::array({100.0}));
  EXPECT_EQ(j["audio_rates"], nlohmann::json::array({16000}));
  EXPECT_DOUBLE_EQ(j["audio_seconds"].get<double>(), 5.0);
}

TEST(CorpusCheck, FindsMismatchesUnknownPhonesAndGaps) {
  testing::TempDir dir;
  make_corpus(dir.path(), 3, 2);
  markers::write_trc(dir.path() / "markers" / "utt0.trc", face_markers(150));                         // 1.5 s of markers
  write_text(dir.path() / "lab" / "utt1.lab", "0 2000000 sil\n2000000 12000000 a\n");       // ends at 1.2 s
  write_text(dir.path() / "lab" / "utt3.lab", "0 2000000 sil\n2000000 10000000 zh\n");      // unseen phone
  markers::MarkerData gappy = face_markers(100);
  for (int f = 30; f < 60; ++f) gappy.at(f, 1) = markers::gap_position();                             // 0.3 s
  gappy.at(70, 0) = markers::gap_position();                                                          // short
  markers::write_trc(dir.path() / "markers" / "utt2.trc", gappy);
  markers::MarkerData lacking = face_markers(100);
  lacking.labels[4] = "nose";  // head_2 gone
  markers::write_trc(dir.path() / "markers" / "utt4.trc", lacking);

  const CheckReport report = check_corpus(load_corpus(dir.path()));
  EXPECT_FALSE(report.ok());
  EXPECT_TRUE(mentions(report.errors, "utt0.trc: markers last 1.500 s, the audio 1.000 s")) << report.to_text();
  EXPECT_TRUE(mentions(report.errors, "utt1.lab: labels end at 1.200 s, the audio at 1.000 s")) << report.to_text();
  EXPECT_TRUE(mentions(report.errors, "utt4.trc: lacks the corpus.toml markers 'head_2'")) << report.to_text();
  EXPECT_TRUE(mentions(report.warnings, "phone 'zh' of the test labels (utt3)")) << report.to_text();
  EXPECT_TRUE(mentions(report.warnings, "utt2.trc: marker 'lip_lower' missing for 30 frames from frame 31"))
      << report.to_text();
  EXPECT_EQ(report.errors.size(), 3u) << report.to_text();
  EXPECT_EQ(report.warnings.size(), 2u) << report.to_text();  // the short gap is no news
  EXPECT_EQ(report.utterances[2].gap_frames, 31);
  EXPECT_EQ(report.utterances[2].long_gaps, 1);
  EXPECT_EQ(report.to_json()["gap_entries"], 31);
}

// A Praat long-form TextGrid of 0..1 s whose one "phones" tier holds `intervals`.
std::string long_textgrid(int count, const std::string& intervals) {
  return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = 1\ntiers? <exists>\nsize = 1\n"
         "item []:\n    item [1]:\n        class = \"IntervalTier\"\n        name = \"phones\"\n        xmin = 0\n"
         "        xmax = 1\n        intervals: size = " + std::to_string(count) + "\n" + intervals;
}

TEST(CorpusCheck, ReadsTextGridPhones) {
  testing::TempDir dir;
  make_corpus(dir.path(), 1, 0);
  fs::remove(dir.path() / "lab" / "utt0.lab");
  write_text(dir.path() / "lab" / "utt0.TextGrid",
             long_textgrid(2, "        intervals [1]:\n            xmin = 0\n"
                              "            xmax = 0.3\n            text = \"sil\"\n        intervals [2]:\n            xmin = 0.3\n"
                              "            xmax = 1\n            text = \"o\"\n"));
  const CheckReport report = check_corpus(load_corpus(dir.path()));
  EXPECT_TRUE(report.ok()) << report.to_text();
  EXPECT_EQ(report.training_phones, (std::vector<std::string>{"o", "sil"}));
  EXPECT_DOUBLE_EQ(report.utterances[0].label_end_seconds, 1.0);
}

TEST(CorpusCheck, ATextGridWithOnlyAnEmptyIntervalIsSilenceAsTrainingReadsIt) {
  // Issue 19's crash: a valid long-form TextGrid whose phones tier holds one empty interval.
  // An empty interval is the corpus's silence (hmm/labels.h, the one reader training uses
  // too), so the check reads one silence and says nothing is said.
  testing::TempDir dir;
  make_corpus(dir.path(), 1, 0);
  fs::remove(dir.path() / "lab" / "utt0.lab");
  write_text(dir.path() / "lab" / "utt0.TextGrid",
             long_textgrid(1, "        intervals [1]:\n            xmin = 0\n            xmax = 1\n            text = \"\"\n"));
  const CheckReport report = check_corpus(load_corpus(dir.path()));
  EXPECT_TRUE(report.ok()) << report.to_text();
  EXPECT_EQ(report.training_phones, (std::vector<std::string>{"sil"}));
  EXPECT_TRUE(mentions(report.warnings, "utt0.TextGrid: only silence phones")) << report.to_text();
}

}  // namespace
}  // namespace speechface::corpus

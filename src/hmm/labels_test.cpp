#include "hmm/labels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "testing.h"

namespace speechface::hmm {

// Readable failures: a Label prints as "start end name/state".
void PrintTo(const Label& l, std::ostream* os) { *os << l.start << ' ' << l.end << ' ' << l.name << '/' << l.state; }
bool operator==(const Label& a, const Label& b) {
  return a.start == b.start && a.end == b.end && a.name == b.name && a.state == b.state;
}

namespace {
namespace fs = std::filesystem;

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(HtkLab, PhoneLevelRoundTrip) {
  testing::TempDir dir;
  const std::vector<Label> labels = {{0, 2500000, "sil"}, {2500000, 3100000, "HH"}, {3100000, 4000000, "AH0"},
                                     {4000000, 4000000, "sp"}, {4000000, 9000000, "sil"}};
  const fs::path path = dir.path() / "u.lab";
  write_htk_lab(path, labels);
  EXPECT_EQ(slurp(path), "0 2500000 sil\n2500000 3100000 HH\n3100000 4000000 AH0\n4000000 4000000 sp\n4000000 9000000 sil\n");
  EXPECT_EQ(read_htk_lab(path), labels);
}

TEST(LabelTimes, FramesAreMatchedByTheirWindowCentres) {
  // Frame t's window (32 ms) is centred at 10 t + 16 ms: a phone starting at 200 ms starts
  // at frame 19 (centre 206 ms; frame 18's centre is 196 ms, still in the phone before).
  EXPECT_EQ(frame_at_label_time(2000000), 19);
  EXPECT_EQ(frame_at_label_time(1960000), 18);
  EXPECT_EQ(frame_at_label_time(1960001), 19);
  EXPECT_EQ(frame_at_label_time(0), 0);
  EXPECT_EQ(frame_at_label_time(100000), 0);
  // Written boundaries sit half-way between two centres and read back to the same frame.
  EXPECT_EQ(label_time_at_frame(19, 100), 2010000);
  for (int b = 0; b <= 100; ++b) EXPECT_EQ(frame_at_label_time(label_time_at_frame(b, 100)), std::min(b, 99)) << b;
  EXPECT_EQ(label_time_at_frame(100, 100), 10000000) << "the end of the audio";
  EXPECT_EQ(label_time_at_frame(0, 100), 0);
  for (int b = 1; b <= 100; ++b) EXPECT_LE(label_time_at_frame(b - 1, 100), label_time_at_frame(b, 100)) << "ordered";
}

TEST(HtkLab, UntimedRoundTrip) {
  testing::TempDir dir;
  const std::vector<Label> labels = {{-1, -1, "sil"}, {-1, -1, "k"}, {-1, -1, "a"}, {-1, -1, "sil"}};
  const fs::path path = dir.path() / "u.lab";
  write_htk_lab(path, labels);
  EXPECT_EQ(slurp(path), "sil\nk\na\nsil\n");
  EXPECT_EQ(read_htk_lab(path), labels);
}

// Two AH in a row: the writer must name the phone again when its states restart.
TEST(HtkLab, StateLevelRoundTrip) {
  testing::TempDir dir;
  std::vector<Label> labels;
  int64_t t = 0;
  for (const char* phone : {"sil", "AH", "AH"}) {
    for (int s = 0; s < 3; ++s, t += 100000) labels.push_back({t, t + 100000, phone, s});
  }
  const fs::path path = dir.path() / "states.lab";
  write_htk_lab(path, labels);
  EXPECT_EQ(slurp(path),
            "0 100000 s2 sil\n100000 200000 s3\n200000 300000 s4\n"
            "300000 400000 s2 AH\n400000 500000 s3\n500000 600000 s4\n"
            "600000 700000 s2 AH\n700000 800000 s3\n800000 900000 s4\n");
  EXPECT_EQ(read_htk_lab(path), labels);
}

// As HVite -f writes it: "start end state score [phone phone_score]".
TEST(HtkLab, ReadsHviteStateAlignmentWithScores) {
  testing::TempDir dir;
  const fs::path path = write(dir.path() / "hvite.lab",
                              "0 200000 s2 -123.45 sil -456.7\n200000 300000 s3 -12.5\n300000 400000 s4 -1.0\n"
                              "400000 600000 s2 -50.0 k -80.25\n600000 700000 s3 -20.0\n700000 800000 s4 -10.25\n");
  const std::vector<Label> expected = {{0, 200000, "sil", 0},      {200000, 300000, "sil", 1}, {300000, 400000, "sil", 2},
                                       {400000, 600000, "k", 0},   {600000, 700000, "k", 1},   {700000, 800000, "k", 2}};
  EXPECT_EQ(read_htk_lab(path), expected);
}

TEST(HtkLab, ScoresAuxLabelsBlankLinesAndMlfTerminator) {
  testing::TempDir dir;
  const fs::path path = write(dir.path() / "x.lab", "\n0 100000 a -12.5 WORD\n\n100000 300000 b\r\n.\n300000 400000 c\n");
  const std::vector<Label> expected = {{0, 100000, "a"}, {100000, 300000, "b"}};
  EXPECT_EQ(read_htk_lab(path), expected);
}

TEST(HtkLab, ANameMayLookLikeANumberAsInHLabel) {
  // espeak-ng's phone "3" (bird), Kaldi-style integer phones, a name-only line with a score.
  testing::TempDir dir;
  const fs::path timed = write(dir.path() / "n.lab", "0 3000000 3\n3000000 5000000 17 -3.5\n5000000 6000000 sil\n");
  const std::vector<Label> expected = {{0, 3000000, "3"}, {3000000, 5000000, "17"}, {5000000, 6000000, "sil"}};
  EXPECT_EQ(read_htk_lab(timed), expected);
  const fs::path names = write(dir.path() / "u.lab", "sil\n3\n42\n");
  const std::vector<Label> untimed = {{-1, -1, "sil"}, {-1, -1, "3"}, {-1, -1, "42"}};
  EXPECT_EQ(read_htk_lab(names), untimed);
}

TEST(HtkLab, TimesInSecondsAreConverted) {
  testing::TempDir dir;
  const fs::path path = write(dir.path() / "sec.lab", "0 0.45 sil\n0.45 1 a\n1 1.25 sil\n");
  const std::vector<Label> expected = {{0, 4500000, "sil"}, {4500000, 10000000, "a"}, {10000000, 12500000, "sil"}};
  EXPECT_EQ(read_htk_lab(path), expected);
}

TEST(HtkLab, MalformedLinesNameFileLineAndWhatWasExpected) {
  testing::TempDir dir;
  struct Case {
    const char* text;
    const char* where;
    const char* says;
  } cases[] = {
      {"0 100 a\n300 200 b\n", ":2: ", "start > end"},
      {"0 100 a\n100 200 b c d\n200\n", ":3: ", "mixes labels with and without times"},
      {"0 100 a\n100 200\n", ":2: ", "unknown line"},
      {"0 100 a\n50 200 b\n", ":2: ", "before the previous label ends"},
      {"a\n0 100 b\n", ":2: ", "mixes labels with and without times"},
      {"0 100 s2\n", ":1: ", "without a phone"},
      {"-5 100 a\n", ":1: ", "negative start"},
  };
  for (const Case& c : cases) {
    const fs::path path = write(dir.path() / "bad.lab", c.text);
    const std::string message = testing::error_message([&] { read_htk_lab(path); });
    EXPECT_NE(message.find(path.string() + c.where), std::string::npos) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.text << " -> " << message;
  }
  const fs::path empty = write(dir.path() / "empty.lab", " \n\n");
  const std::string message = testing::error_message([&] { read_htk_lab(empty); });
  EXPECT_NE(message.find(empty.string()), std::string::npos) << message;
  EXPECT_NE(message.find("no labels"), std::string::npos) << message;
}

TEST(HtkLab, WriterRefusesNamesItCouldNotReadBack) {
  testing::TempDir dir;
  EXPECT_THROW(write_htk_lab(dir.path() / "x.lab", {{0, 1, "two words"}}), Error);
  EXPECT_THROW(write_htk_lab(dir.path() / "x.lab", {{0, 1, ""}}), Error);
  EXPECT_THROW(write_htk_lab(dir.path() / "x.lab", {{5, 1, "a"}}), Error);
  EXPECT_FALSE(fs::exists(dir.path() / "x.lab"));  // nothing half-written
}

// ---- TextGrid ------------------------------------------------------------------------

// One grid, two tiers (words, then phones), an empty interval and an escaped quote.
const char* kLongTextGrid = R"(File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0
xmax = 1.5
tiers? <exists>
size = 3
item []:
    item [1]:
        class = "IntervalTier"
        name = "words"
        xmin = 0
        xmax = 1.5
        intervals: size = 2
        intervals [1]:
            xmin = 0
            xmax = 0.3
            text = ""
        intervals [2]:
            xmin = 0.3
            xmax = 1.5
            text = "say ""hi"""
    item [2]:
        class = "TextTier"
        name = "events"
        xmin = 0
        xmax = 1.5
        points: size = 1
        points [1]:
            number = 0.7
            mark = "click"
    item [3]:
        class = "IntervalTier"
        name = "phones"
        xmin = 0
        xmax = 1.5
        intervals: size = 4
        intervals [1]:
            xmin = 0
            xmax = 0.3
            text = ""
        intervals [2]:
            xmin = 0.3
            xmax = 0.75
            text = "S"
        intervals [3]:
            xmin = 0.75
            xmax = 1.2
            text = " EY1 "
        intervals [4]:
            xmin = 1.2
            xmax = 1.5
            text = ""
)";

const char* kShortTextGrid = R"(File type = "ooTextFile"
Object class = "TextGrid"

0
1.5
<exists>
3
"IntervalTier"
"words"
0
1.5
2
0
0.3
""
0.3
1.5
"say ""hi"""
"TextTier"
"events"
0
1.5
1
0.7
"click"
"IntervalTier"
"phones"
0
1.5
4
0
0.3
""
0.3
0.75
"S"
0.75
1.2
"EY1"
1.2
1.5
""
)";

const std::vector<Label> kGridPhones = {
    {0, 3000000, "sil"}, {3000000, 7500000, "S"}, {7500000, 12000000, "EY1"}, {12000000, 15000000, "sil"}};

TEST(TextGrid, LongFormat) {
  testing::TempDir dir;
  EXPECT_EQ(read_textgrid_phones(write(dir.path() / "long.TextGrid", kLongTextGrid)), kGridPhones);
}

TEST(TextGrid, ShortFormat) {
  testing::TempDir dir;
  EXPECT_EQ(read_textgrid_phones(write(dir.path() / "short.TextGrid", kShortTextGrid)), kGridPhones);
}

TEST(TextGrid, Utf16AsPraatWritesForNonAsciiLabels) {
  testing::TempDir dir;
  std::string utf16 = "\xFF\xFE";
  for (const char c : std::string(kLongTextGrid)) {
    utf16 += c;
    utf16 += '\0';
  }
  EXPECT_EQ(read_textgrid_phones(write(dir.path() / "utf16.TextGrid", utf16)), kGridPhones);
}

TEST(TextGrid, FallsBackToATierNamedLikePhones) {
  testing::TempDir dir;
  std::string grid = kShortTextGrid;
  grid.replace(grid.find("\"phones\""), 8, "\"MAU phonemes\"");
  EXPECT_EQ(read_textgrid_phones(write(dir.path() / "mau.TextGrid", grid)), kGridPhones);
}

TEST(TextGrid, ErrorsSayWhatIsMissing) {
  testing::TempDir dir;
  std::string no_phones = kShortTextGrid;
  no_phones.replace(no_phones.find("\"phones\""), 8, "\"syllables\"");
  const fs::path a = write(dir.path() / "a.TextGrid", no_phones);
  std::string message = testing::error_message([&] { read_textgrid_phones(a); });
  EXPECT_NE(message.find(a.string()), std::string::npos) << message;
  EXPECT_NE(message.find("\"words\", \"events\", \"syllables\""), std::string::npos) << message;

  const std::string cut_text = std::string(kLongTextGrid).substr(0, std::string(kLongTextGrid).find("text = \" EY1"));
  const fs::path cut = write(dir.path() / "cut.TextGrid", cut_text);
  message = testing::error_message([&] { read_textgrid_phones(cut); });
  EXPECT_NE(message.find(cut.string() + ":"), std::string::npos) << message;
  EXPECT_NE(message.find("file ends early"), std::string::npos) << message;

  const fs::path lab_like = write(dir.path() / "lab.TextGrid", "0 100000 sil\n");
  message = testing::error_message([&] { read_textgrid_phones(lab_like); });
  EXPECT_NE(message.find(lab_like.string() + ":1"), std::string::npos) << message;

  // Fuzzing (2026-12-17) found a tier count of 1e63 converted to int: undefined behaviour.
  std::string huge = kShortTextGrid;
  huge.replace(huge.find("\n3\n"), 3, "\n1.11111e63\n");
  const fs::path big = write(dir.path() / "big.TextGrid", huge);
  message = testing::error_message([&] { read_textgrid_phones(big); });
  EXPECT_NE(message.find(big.string() + ":"), std::string::npos) << message;
  EXPECT_NE(message.find("expected a count (0..10^8)"), std::string::npos) << message;
}

// ---- sequences, dispatch, stress -----------------------------------------------------

TEST(PhoneSequence, ReadsLjspeechTranscriptions) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const std::vector<std::string> phones = read_phone_sequence(data / "ljspeech/phones/LJ001-0001.txt");
  ASSERT_GT(phones.size(), 5u);
  // The file begins "P R IH1 N T IH0 NG sp" ("printing,").
  EXPECT_EQ(std::vector<std::string>(phones.begin(), phones.begin() + 8),
            (std::vector<std::string>{"P", "R", "IH1", "N", "T", "IH0", "NG", "sp"}));
  for (const auto& p : phones) EXPECT_EQ(p.find_first_of(" \t\r\n"), std::string::npos);
}

TEST(ReadLabels, DispatchesOnTheExtension) {
  testing::TempDir dir;
  EXPECT_EQ(read_labels(write(dir.path() / "a.txt", "sil k\n a  sil\n")),
            (std::vector<Label>{{-1, -1, "sil"}, {-1, -1, "k"}, {-1, -1, "a"}, {-1, -1, "sil"}}));
  EXPECT_EQ(read_labels(write(dir.path() / "b.lab", "0 100000 k\n")), (std::vector<Label>{{0, 100000, "k"}}));
  EXPECT_EQ(read_labels(write(dir.path() / "c.textgrid", kShortTextGrid)), kGridPhones);
  const fs::path wav = write(dir.path() / "d.wav", "RIFF");
  EXPECT_NE(testing::error_message([&] { read_labels(wav); }).find(wav.string()), std::string::npos);
  const fs::path empty = write(dir.path() / "e.txt", "\n");
  EXPECT_NE(testing::error_message([&] { read_labels(empty); }).find("no phones"), std::string::npos);
}

TEST(FoldStress, DropsOnlyArpabetStressDigits) {
  EXPECT_EQ(fold_stress("AH0"), "AH");
  EXPECT_EQ(fold_stress("ER1"), "ER");
  EXPECT_EQ(fold_stress("EY2"), "EY");
  EXPECT_EQ(fold_stress("AH"), "AH");
  EXPECT_EQ(fold_stress("sil"), "sil");
  EXPECT_EQ(fold_stress("a:"), "a:");
  EXPECT_EQ(fold_stress("7"), "7");
  EXPECT_EQ(fold_stress(""), "");
}

}  // namespace
}  // namespace speechface::hmm

namespace speechface::hmm {
namespace {
// Issue 33: nan, inf, hex floats and over-long digit strings were read as times (llround of
// nan, atoi of 30 digits). None is a time: the line is not a timed label, and a file that
// mixes it with timed ones says so.
TEST(HtkLab, TimesAreFiniteDecimalNumbersOnly) {
  testing::TempDir dir;
  for (const char* bad : {"nan", "inf", "0x10", "1e400", "999999999999999999999999999999"}) {
    const std::filesystem::path path = dir.path() / "bad.lab";
    std::ofstream(path, std::ios::binary) << "0 100 a\n" << bad << " 200 b\n";
    EXPECT_THROW(read_htk_lab(path), Error) << bad;
  }
  const std::filesystem::path seconds = dir.path() / "s.lab";
  std::ofstream(seconds, std::ios::binary) << "0.000 0.450 sil\n0.450 1.5e0 a\n";
  const std::vector<Label> l = read_htk_lab(seconds);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[1].end, 15000000);
}
}  // namespace
}  // namespace speechface::hmm

#include "hmm/labels.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "audio/audio.h"
#include "audio/features.h"
#include "core/atomic_file.h"
#include "core/file.h"
#include "core/error.h"

namespace speechface::hmm {
namespace fs = std::filesystem;
namespace {

constexpr double kHtkUnitsPerSecond = 1e7;  // HTK label times count 100 ns

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A plain decimal number, finite: no nan, inf or hex floats.
bool is_number(const std::string& s) {
  if (s.empty() || s.size() > 32) return false;
  for (const char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

// A label time: a number within a day, in seconds or in 100 ns units, so that neither
// llround nor strtoll can overflow.
bool is_time(const std::string& s) {
  return is_number(s) && std::abs(std::strtod(s.c_str(), nullptr)) <= 864000000000.0;
}

bool is_integer(const std::string& s) {
  const size_t first = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  return s.size() > first && std::all_of(s.begin() + static_cast<std::ptrdiff_t>(first), s.end(),
                                         [](unsigned char c) { return std::isdigit(c); });
}

// "s2", "s3", ...: HTK's names for emitting states (state 1 is the non-emitting entry).
std::optional<int> htk_state_number(const std::string& name) {
  if (name.size() < 2 || name[0] != 's' || !is_integer(name.substr(1)) || name[1] == '-' || name[1] == '+') {
    return std::nullopt;
  }
  if (name.size() > 4) return std::nullopt;  // s2..s999: no model has more states
  const int n = std::atoi(name.c_str() + 1);
  return n >= 2 ? std::optional<int>(n) : std::nullopt;
}

}  // namespace

std::vector<Label> read_htk_lab(const fs::path& path) {
  const std::string text = read_file(path, "the label file");
  std::vector<std::pair<int, std::vector<std::string>>> lines;  // (line number, words)
  {
    std::istringstream in(text);
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      std::vector<std::string> words = split_words(line);
      if (words.empty()) continue;
      if (words[0] == "." || words[0] == "///") break;  // MLF terminator; only the first alternative is read
      lines.emplace_back(number, std::move(words));
    }
  }
  if (lines.empty()) fail_in_file(path, "no labels; expected lines \"start end name\" (HTK, 100 ns units) or \"name\"");

  // HTK writes integer 100 ns units. Some tools write seconds with a decimal point in the
  // same layout (e.g. "0.000 0.450 sil"): when any time has one, the file is in seconds.
  bool seconds = false;
  for (const auto& [number, w] : lines) {
    if (w.size() >= 3 && is_time(w[0]) && is_time(w[1])) {
      seconds = seconds || !is_integer(w[0]) || !is_integer(w[1]);
    }
  }
  auto to_units = [&](const std::string& s) {
    return seconds ? static_cast<int64_t>(std::llround(std::strtod(s.c_str(), nullptr) * kHtkUnitsPerSecond))
                   : static_cast<int64_t>(std::strtoll(s.c_str(), nullptr, 10));
  };

  std::vector<Label> labels;
  std::optional<bool> timed;
  for (const auto& [number, w] : lines) {
    const FileLoc where{path.string(), number};
    Label label;
    size_t rest = 0;  // index of the first word after the name
    // HLabel's grammar: [start [end]] name [score] [auxname [auxscore] ...]. Two leading
    // numbers are times and the third word is the name whatever it looks like (espeak-ng's
    // phone "3", Kaldi's integer phones); a line of one word is a name.
    if (w.size() == 1 || (!is_number(w[0]) && w.size() >= 1)) {
      label.name = w[0];
      rest = 1;
    } else if (w.size() >= 3 && is_time(w[0]) && is_time(w[1])) {
      label.start = to_units(w[0]);
      label.end = to_units(w[1]);
      label.name = w[2];
      rest = 3;
      if (label.start < 0) throw Error(where, "negative start time " + w[0]);
      if (label.start > label.end) throw Error(where, "start > end (" + w[0] + " > " + w[1] + ")");
      if (!labels.empty() && label.start < labels.back().end) {
        throw Error(where, "label starts at " + w[0] + ", before the previous label ends; expected labels in time order");
      }
    } else {
      throw Error(where, "unknown line; expected \"start end name [score...]\" (HTK, 100 ns units) or \"name\"");
    }
    const bool has_time = label.start >= 0;
    if (timed && *timed != has_time) throw Error(where, "mixes labels with and without times");
    timed = has_time;

    if (const auto state = htk_state_number(label.name); state && has_time) {
      // State-level: "start end sN [score] [phone [score]]"; the phone is named on its
      // first state and holds for the states after it.
      label.state = *state - 2;
      if (rest < w.size() && is_number(w[rest])) ++rest;
      if (rest < w.size()) {
        label.name = w[rest];
      } else if (!labels.empty() && labels.back().state >= 0 && labels.back().state < label.state) {
        label.name = labels.back().name;
      } else {
        throw Error(where, "state label " + w[2] + " without a phone; expected \"start end " + w[2] +
                               " [score] phone\" on the first state of each phone");
      }
    }
    labels.push_back(std::move(label));
  }
  return labels;
}

void write_htk_lab(const fs::path& path, const std::vector<Label>& labels) {
  std::ostringstream out;
  for (size_t i = 0; i < labels.size(); ++i) {
    const Label& l = labels[i];
    if (l.name.empty() || std::any_of(l.name.begin(), l.name.end(), [](unsigned char c) { return std::isspace(c); })) {
      throw Error(path.string() + ": label " + std::to_string(i + 1) + " has an empty name or one with spaces: \"" +
                  l.name + "\"");
    }
    if (l.start < 0) {
      out << l.name << '\n';
      continue;
    }
    if (l.start > l.end) throw Error(path.string() + ": label " + std::to_string(i + 1) + " (" + l.name + ") has start > end");
    out << l.start << ' ' << l.end << ' ';
    if (l.state < 0) {
      out << l.name << '\n';
      continue;
    }
    const Label* previous = i > 0 ? &labels[i - 1] : nullptr;
    const bool first_state_of_phone =
        !previous || previous->state < 0 || previous->name != l.name || previous->state >= l.state;
    out << 's' << (l.state + 2);
    if (first_state_of_phone) out << ' ' << l.name;
    out << '\n';
  }
  write_file_atomic(path, out.str());
}

// ---- Praat TextGrid ----------------------------------------------------------------

namespace {

// Praat writes UTF-16 (with a byte-order mark) when a label needs it; the rest of this
// reader works on UTF-8.
std::string to_utf8(const std::string& raw) {
  if (raw.size() >= 3 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) return raw.substr(3);
  if (raw.size() < 2) return raw;
  const bool le = raw[0] == '\xFF' && raw[1] == '\xFE', be = raw[0] == '\xFE' && raw[1] == '\xFF';
  if (!le && !be) return raw;
  std::string out;
  auto unit = [&](size_t i) {
    const auto a = static_cast<unsigned char>(raw[i]), b = static_cast<unsigned char>(raw[i + 1]);
    return static_cast<char32_t>(le ? (b << 8 | a) : (a << 8 | b));
  };
  for (size_t i = 2; i + 1 < raw.size(); i += 2) {
    char32_t c = unit(i);
    if (c >= 0xD800 && c < 0xDC00 && i + 3 < raw.size()) {
      c = 0x10000 + ((c - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
      i += 2;
    }
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

struct Token {
  enum Kind { kNumber, kString, kFlag } kind;
  std::string text;
  int line;
};

// The long and the short text formats carry the same values in the same order; the long
// one adds "key =" names, "[n]" indices and "!" comments, which Praat itself reads as
// comments. So both reduce to one stream of numbers, "strings" and <flags>.
std::vector<Token> textgrid_tokens(const fs::path& path, const std::string& text) {
  std::vector<Token> tokens;
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '"') {
      std::string s;
      const int start_line = line;
      for (++i;; ++i) {
        if (i >= text.size()) throw Error(FileLoc{path.string(), start_line}, "string never closed (missing \")");
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {  // "" is an escaped quote
            s += '"';
            ++i;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        s += text[i];
      }
      tokens.push_back({Token::kString, s, start_line});
    } else if (c == '!') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '[') {
      while (i < text.size() && text[i] != ']' && text[i] != '\n') ++i;
    } else if (c == '<') {
      const size_t end = text.find('>', i);
      if (end == std::string::npos) throw Error(FileLoc{path.string(), line}, "flag never closed (missing >)");
      tokens.push_back({Token::kFlag, text.substr(i + 1, end - i - 1), line});
      i = end + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      size_t end = i;
      while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
      tokens.push_back({Token::kNumber, text.substr(i, end - i), line});
      i = end;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;  // a key name
    } else {
      ++i;  // '=', ':', '?', spaces: comments to Praat
    }
  }
  return tokens;
}

class TokenReader {
 public:
  TokenReader(const fs::path& path, std::vector<Token> tokens) : path_(path), tokens_(std::move(tokens)) {}
  std::string string(const char* what) { return next(Token::kString, what).text; }
  double number(const char* what) {
    const Token& t = next(Token::kNumber, what);
    if (!is_number(t.text)) throw Error(FileLoc{path_.string(), t.line}, "expected a number for " + std::string(what) + ", found " + t.text);
    return std::strtod(t.text.c_str(), nullptr);
  }
  int count(const char* what) {
    const double n = number(what);
    // Bounded before the cast: 1e63 intervals is no count (and converting it is undefined).
    if (n < 0 || n != std::floor(n) || n > 1e8)
      throw Error(FileLoc{path_.string(), last_line_}, std::string("expected a count (0..10^8) for ") + what);
    return static_cast<int>(n);
  }
  std::string flag(const char* what) { return next(Token::kFlag, what).text; }
  int line() const { return last_line_; }

 private:
  const Token& next(Token::Kind kind, const char* what) {
    static const char* kinds[] = {"a number", "a quoted string", "a <flag>"};
    if (pos_ >= tokens_.size()) {
      throw Error(FileLoc{path_.string(), last_line_}, std::string("file ends early; expected ") + kinds[kind] + " for " + what);
    }
    const Token& t = tokens_[pos_++];
    last_line_ = t.line;
    if (t.kind != kind) {
      throw Error(FileLoc{path_.string(), t.line},
                  std::string("expected ") + kinds[kind] + " for " + what + ", found \"" + t.text + "\"");
    }
    return t;
  }
  fs::path path_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  int last_line_ = 1;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

}  // namespace

std::vector<Label> read_textgrid_phones(const fs::path& path, const PauseNames& pauses) {
  TokenReader in(path, textgrid_tokens(path, to_utf8(read_file(path, "the label file"))));
  if (in.string("the file type") != "ooTextFile") {
    throw Error(FileLoc{path.string(), in.line()}, "not a Praat text file; expected File type = \"ooTextFile\"");
  }
  if (const std::string cls = in.string("the object class"); cls != "TextGrid") {
    throw Error(FileLoc{path.string(), in.line()}, "object class is \"" + cls + "\"; expected \"TextGrid\"");
  }
  in.number("xmin");
  in.number("xmax");
  if (in.flag("tiers? <exists>") != "exists") fail_in_file(path, "TextGrid has no tiers");
  const int tiers = in.count("the number of tiers");

  struct Tier {
    std::string name;
    std::vector<Label> intervals;
  };
  std::vector<Tier> interval_tiers;
  std::vector<std::string> names;
  for (int t = 0; t < tiers; ++t) {
    const std::string cls = in.string("the tier class");
    Tier tier;
    tier.name = in.string("the tier name");
    names.push_back(tier.name);
    in.number("tier xmin");
    in.number("tier xmax");
    const int size = in.count("the number of intervals or points");
    if (cls == "IntervalTier") {
      for (int i = 0; i < size; ++i) {
        const double xmin = in.number("interval xmin"), xmax = in.number("interval xmax");
        const int line = in.line();
        const std::string text = trim(in.string("interval text"));
        if (xmin > xmax) throw Error(FileLoc{path.string(), line}, "interval with xmin > xmax");
        tier.intervals.push_back({std::llround(xmin * kHtkUnitsPerSecond), std::llround(xmax * kHtkUnitsPerSecond),
                                  text.empty() ? pauses.silence : text, -1});
      }
      interval_tiers.push_back(std::move(tier));
    } else if (cls == "TextTier") {
      for (int i = 0; i < size; ++i) {
        in.number("point time");
        in.string("point mark");
      }
    } else {
      throw Error(FileLoc{path.string(), in.line()}, "unknown tier class \"" + cls + "\"; expected IntervalTier or TextTier");
    }
  }

  const Tier* chosen = nullptr;
  for (const Tier& t : interval_tiers) {
    if (lower(t.name) == "phones") {
      chosen = &t;
      break;
    }
  }
  for (const Tier& t : interval_tiers) {
    if (!chosen && lower(t.name).find("phone") != std::string::npos) chosen = &t;
  }
  if (!chosen) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
    fail_in_file(path, "no interval tier named \"phones\" (or containing \"phone\"); tiers: " + (list.empty() ? "none" : list));
  }
  if (chosen->intervals.empty()) fail_in_file(path, "tier \"" + chosen->name + "\" has no intervals");
  return chosen->intervals;
}

std::vector<std::string> read_phone_sequence(const fs::path& path) {
  std::vector<std::string> phones = split_words(read_file(path, "the label file"));
  if (phones.empty()) fail_in_file(path, "no phones; expected whitespace-separated phone names");
  return phones;
}

std::vector<Label> read_labels(const fs::path& path, const PauseNames& pauses) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".lab") return read_htk_lab(path);
  if (ext == ".textgrid") return read_textgrid_phones(path, pauses);
  if (ext == ".txt") {
    std::vector<Label> labels;
    for (std::string& p : read_phone_sequence(path)) labels.push_back({-1, -1, std::move(p), -1});
    return labels;
  }
  fail_in_file(path, "unknown label format; expected .lab (HTK), .TextGrid (Praat) or .txt (phone sequence)");
}

std::string fold_stress(std::string_view phone) {
  // ARPAbet marks vowel stress with one trailing digit 0, 1 or 2 after letters.
  if (phone.size() >= 2 && (phone.back() == '0' || phone.back() == '1' || phone.back() == '2') &&
      std::isalpha(static_cast<unsigned char>(phone[phone.size() - 2]))) {
    phone.remove_suffix(1);
  }
  return std::string(phone);
}

// One frame shift and the window's half length in HTK units (100 ns): 10 ms and 16 ms.
constexpr int64_t kShiftUnits = 100000;
constexpr int64_t kCentreUnits = static_cast<int64_t>(audio::kFrameLength) * 10000000 / (2 * audio::kSampleRate);

int frame_at_label_time(int64_t units) {
  // The first frame t with t * shift + centre >= T.
  const int64_t after_first_centre = units - kCentreUnits;
  if (after_first_centre <= 0) return 0;
  return static_cast<int>((after_first_centre + kShiftUnits - 1) / kShiftUnits);
}

int64_t label_time_at_frame(int frame, int frames) {
  if (frame <= 0) return 0;
  // The last frame's centre lies past the end of the audio (it is mostly zero padding), so
  // no boundary is written after the end: times stay ordered and inside the recording.
  const int64_t end = static_cast<int64_t>(frames) * kShiftUnits;
  return std::min(end, static_cast<int64_t>(frame) * kShiftUnits + kCentreUnits - kShiftUnits / 2);
}

}  // namespace speechface::hmm

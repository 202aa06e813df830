#include "hmm/mmf.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/file.h"
#include "core/error.h"

namespace speechface::hmm {
namespace {

// Bounds on the counts a model file declares: generous for any HTK model (25-100 dims,
// 3-7 states, up to hundreds of mixtures), small enough that no count becomes an absurd
// allocation before the data that should follow it is found missing.
constexpr int kMaxCount = 10000000;
constexpr int kMaxVectorSize = 4096;
constexpr int kMaxStates = 1000;
constexpr int kMaxMixtures = 65536;

struct Token {
  enum Kind { kEnd, kKeyword, kMacro, kWord } kind = kEnd;
  std::string text;  // keyword upper-cased without <>, macro letter lower-cased, word as is
  int line = 0, column = 0;
};

class Lexer {
 public:
  Lexer(std::string_view text, std::string file) : text_(text), file_(std::move(file)) { advance(); }

  const Token& peek() const { return current_; }
  Token next() {
    Token t = current_;
    advance();
    return t;
  }
  [[noreturn]] void fail(const Token& at, const std::string& expected) const {
    const std::string found = at.kind == Token::kEnd       ? "the end of the file"
                              : at.kind == Token::kKeyword ? "<" + at.text + ">"
                              : at.kind == Token::kMacro   ? "~" + at.text
                                                           : "\"" + at.text + "\"";
    throw Error(FileLoc{file_, at.line, at.column}, "expected " + expected + ", found " + found);
  }
  bool at_keyword(const char* k) const { return current_.kind == Token::kKeyword && current_.text == k; }
  void expect_keyword(const char* k) {
    if (!at_keyword(k)) fail(current_, std::string("<") + k + ">");
    advance();
  }
  std::string expect_word(const std::string& what) {
    if (current_.kind != Token::kWord) fail(current_, what);
    return next().text;
  }
  double expect_number(const std::string& what) {
    const Token t = current_;
    if (t.kind != Token::kWord) fail(t, what);
    double v = 0.0;
    const char* b = t.text.data();
    const char* e = b + t.text.size();
    if (*b == '+') ++b;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || ptr != e) fail(t, what);
    advance();
    return v;
  }
  // An integer in [min_value, max_value]: the bound keeps a hostile count (a vector size of
  // 2.5e9, a 10^6-state model) from becoming an allocation, and the range check comes before
  // the conversion, which is undefined for values an int cannot hold.
  int expect_int(const std::string& what, int min_value, int max_value = kMaxCount) {
    const Token t = current_;
    const double v = expect_number(what);
    if (!(v >= min_value && v <= max_value) || v != std::floor(v))
      fail(t, what + " in " + std::to_string(min_value) + ".." + std::to_string(max_value));
    return static_cast<int>(v);
  }

 private:
  void advance() {
    skip_space();
    current_ = Token{};
    current_.line = line_;
    current_.column = static_cast<int>(pos_ - line_start_) + 1;
    if (pos_ >= text_.size()) return;
    const char c = text_[pos_];
    if (c == '<') {
      const std::size_t close = text_.find('>', pos_);
      if (close == std::string_view::npos) {
        current_.kind = Token::kWord;
        current_.text = "<";
        fail(current_, "a keyword closed by '>'");
      }
      current_.kind = Token::kKeyword;
      for (std::size_t i = pos_ + 1; i < close; ++i)
        current_.text += static_cast<char>(std::toupper(static_cast<unsigned char>(text_[i])));
      pos_ = close + 1;
    } else if (c == '~' && pos_ + 1 < text_.size()) {
      current_.kind = Token::kMacro;
      current_.text = static_cast<char>(std::tolower(static_cast<unsigned char>(text_[pos_ + 1])));
      pos_ += 2;
    } else if (c == '"') {
      const std::size_t close = text_.find('"', pos_ + 1);
      if (close == std::string_view::npos) {
        current_.kind = Token::kWord;
        current_.text = "\"";
        fail(current_, "a closing quote");
      }
      current_.kind = Token::kWord;
      current_.text = std::string(text_.substr(pos_ + 1, close - pos_ - 1));
      pos_ = close + 1;
    } else {
      current_.kind = Token::kWord;
      const std::size_t start = pos_;
      while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) && text_[pos_] != '<' &&
             text_[pos_] != '~')
        ++pos_;
      current_.text = std::string(text_.substr(start, pos_ - start));
    }
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
      ++pos_;
    }
  }

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0, line_start_ = 0;
  int line_ = 1;
  Token current_;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : lex_(text, file), file_(file) {}

  HmmSet parse() {
    while (lex_.peek().kind != Token::kEnd) {
      const Token t = lex_.next();
      if (t.kind != Token::kMacro) lex_.fail(t, "a macro (~o, ~h, ~s, ~t, ~v, ~u, ~m)");
      if (t.text == "o") {
        global_options();
        continue;
      }
      const std::string name = lex_.expect_word("a quoted macro name");
      if (t.text == "h") {
        hmm(name, t);
      } else if (t.text == "s") {
        shared_states_[name] = add_state(state_body(), name);
      } else if (t.text == "t") {
        const int index = set_.add_transition({transp(), name});
        shared_transitions_[name] = index;
      } else if (t.text == "v") {
        lex_.expect_keyword("VARIANCE");
        variances_[name] = vector();
        if (name == "varFloor1") set_.variance_floor = variances_[name];
      } else if (t.text == "u") {
        lex_.expect_keyword("MEAN");
        means_[name] = vector();
      } else if (t.text == "m") {
        mixtures_[name] = gaussian();
      } else {
        lex_.fail(t, "a supported macro (~o ~h ~s ~t ~v ~u ~m)");
      }
    }
    if (dimension_ <= 0) throw Error(FileLoc{file_, 0, 0}, "no <VECSIZE> given (expected a ~o header)");
    HmmSet out(dimension_);
    out.variance_floor = set_.variance_floor;
    out.parameter_kind = set_.parameter_kind;
    for (const auto& s : set_.states()) out.add_state(s);
    for (const auto& t : set_.transitions()) out.add_transition(t);
    for (const auto& [m, at] : pending_models_) {
      try {
        out.add_model(m);
      } catch (const Error& e) {
        throw Error(FileLoc{file_, at.line, at.column}, e.what());
      }
    }
    try {
      out.validate();
    } catch (const Error& e) {
      throw Error(FileLoc{file_, 0, 0}, e.what());
    }
    return out;
  }

 private:
  // <STREAMINFO> 1 n, <VECSIZE> n, <NULLD>, <DIAGC>, and the parameter kind (<MFCC_D_A_0>, <USER>).
  void global_options() {
    while (lex_.peek().kind == Token::kKeyword && !lex_.at_keyword("BEGINHMM") && !lex_.at_keyword("NUMSTATES")) {
      const Token t = lex_.next();
      if (t.text == "STREAMINFO") {
        const Token at = lex_.peek();
        if (lex_.expect_int("a stream count", 1) != 1) lex_.fail(at, "a single stream (1)");
        set_dimension(lex_.expect_int("the stream's vector size", 1, kMaxVectorSize), at);
      } else if (t.text == "VECSIZE") {
        const Token at = lex_.peek();
        set_dimension(lex_.expect_int("a vector size", 1, kMaxVectorSize), at);
      } else if (t.text == "HMMSETID") {
        lex_.expect_word("an HMM set identifier");
      } else if (t.text == "DIAGC" || t.text == "NULLD" || t.text == "INVDIAGC") {
        if (t.text == "INVDIAGC") lex_.fail(t, "<DIAGC> (inverse variances are not supported)");
      } else if (t.text == "FULLC" || t.text == "LLTC" || t.text == "XFORMC" || t.text == "POLYD" ||
                 t.text == "GEND" || t.text == "FOURD") {
        lex_.fail(t, "diagonal covariance without durations (<DIAGC>, <NULLD>)");
      } else {
        set_.parameter_kind = t.text;  // <MFCC_D_A_0>, <USER>, ...
      }
    }
  }

  void set_dimension(int n, const Token& at) {
    if (dimension_ > 0 && n != dimension_) lex_.fail(at, "vector size " + std::to_string(dimension_));
    dimension_ = n;
  }

  Eigen::VectorXd vector() {
    const Token at = lex_.peek();
    const int n = lex_.expect_int("a vector size", 1, kMaxVectorSize);
    if (n != dimension_) lex_.fail(at, "vector size " + std::to_string(dimension_) + " (from <VECSIZE>)");
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = lex_.expect_number("a number (" + std::to_string(n) + " expected)");
    return v;
  }

  Eigen::MatrixXd transp() {
    if (lex_.peek().kind == Token::kMacro) {
      const Token t = lex_.next();
      if (t.text != "t") lex_.fail(t, "~t or <TRANSP>");
      return set_.transitions().at(lookup(shared_transitions_, t)).probs;
    }
    lex_.expect_keyword("TRANSP");
    const int n = lex_.expect_int("a matrix size", 3, kMaxStates);
    Eigen::MatrixXd a(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) a(r, c) = lex_.expect_number("a transition probability");
    return a;
  }

  Gaussian gaussian() {
    if (dimension_ <= 0) lex_.fail(lex_.peek(), "a ~o header with <VECSIZE> before any model");
    Gaussian g;
    if (lex_.peek().kind == Token::kMacro && lex_.peek().text == "u") {
      g.mean = lookup_name(means_);
    } else {
      lex_.expect_keyword("MEAN");
      g.mean = vector();
    }
    if (lex_.peek().kind == Token::kMacro && lex_.peek().text == "v") {
      g.variance = lookup_name(variances_);
    } else {
      lex_.expect_keyword("VARIANCE");
      g.variance = vector();
    }
    if ((g.variance.array() <= 0.0).any()) lex_.fail(lex_.peek(), "positive variances before this point");
    g.update_gconst();
    if (lex_.at_keyword("GCONST")) {
      lex_.next();
      g.gconst = lex_.expect_number("the GCONST value");
    }
    return g;
  }

  Gmm state_body() {
    Gmm gmm;
    int declared = 1;
    if (lex_.at_keyword("NUMMIXES")) {
      lex_.next();
      declared = lex_.expect_int("a mixture count", 1, kMaxMixtures);
    }
    if (lex_.at_keyword("SWEIGHTS")) lex_.fail(lex_.peek(), "a single-stream state (no <SWEIGHTS>)");
    if (declared == 1 && !lex_.at_keyword("MIXTURE")) {
      gmm.weights.push_back(1.0);
      gmm.components.push_back(mixture_or_macro());
      return gmm;
    }
    while (lex_.at_keyword("MIXTURE")) {
      lex_.next();
      const Token at = lex_.peek();
      const int index = lex_.expect_int("a mixture index", 1, kMaxMixtures);
      if (index > declared) lex_.fail(at, "a mixture index up to <NUMMIXES> " + std::to_string(declared));
      gmm.weights.push_back(lex_.expect_number("a mixture weight"));
      gmm.components.push_back(mixture_or_macro());
    }
    if (gmm.components.empty()) lex_.fail(lex_.peek(), "<MIXTURE>");
    return gmm;
  }

  Gaussian mixture_or_macro() {
    if (lex_.peek().kind == Token::kMacro && lex_.peek().text == "m") return lookup_name(mixtures_);
    return gaussian();
  }

  void hmm(const std::string& name, const Token& at) {
    lex_.expect_keyword("BEGINHMM");
    global_options();
    lex_.expect_keyword("NUMSTATES");
    const int n = lex_.expect_int("a state count (at least 3)", 3, kMaxStates);
    HmmModel model;
    model.name = name;
    model.states.assign(static_cast<std::size_t>(n - 2), -1);
    while (lex_.at_keyword("STATE")) {
      lex_.next();
      const Token st = lex_.peek();
      const int index = lex_.expect_int("a state number", 2, kMaxStates);
      if (index > n - 1) lex_.fail(st, "a state number from 2 to " + std::to_string(n - 1));
      int pool = -1;
      if (lex_.peek().kind == Token::kMacro && lex_.peek().text == "s") {
        pool = lookup_name(shared_states_);
      } else {
        pool = add_state(state_body(), "");
      }
      model.states[static_cast<std::size_t>(index - 2)] = pool;
    }
    for (std::size_t i = 0; i < model.states.size(); ++i)
      if (model.states[i] < 0) lex_.fail(lex_.peek(), "<STATE> " + std::to_string(i + 2) + " of model " + name);
    if (lex_.peek().kind == Token::kMacro) {
      const Token t = lex_.next();
      if (t.text != "t") lex_.fail(t, "~t or <TRANSP>");
      model.transition = lookup(shared_transitions_, t);
    } else {
      const Token tp = lex_.peek();
      Eigen::MatrixXd a = transp();
      if (a.rows() != n) lex_.fail(tp, "<TRANSP> " + std::to_string(n) + " to match <NUMSTATES>");
      model.transition = set_.add_transition({std::move(a), ""});
    }
    lex_.expect_keyword("ENDHMM");
    pending_models_.emplace_back(std::move(model), at);
  }

  int add_state(Gmm g, const std::string& macro) { return set_.add_state({std::move(g), macro}); }

  // After a macro token: reads its name and checks `map` defines it.
  template <class Map>
  typename Map::const_iterator defined(const Map& map, const std::string& macro_letter) {
    const Token name = lex_.peek();
    const std::string n = lex_.expect_word("a quoted macro name");
    const auto it = map.find(n);
    if (it == map.end()) lex_.fail(name, "a ~" + macro_letter + " macro defined earlier");
    return it;
  }
  template <class Map>
  int lookup(const Map& map, const Token& macro_token) {
    return defined(map, macro_token.text)->second;
  }
  // Consumes "~x name" and returns the macro's value.
  template <class Map>
  typename Map::mapped_type lookup_name(const Map& map) {
    const Token macro = lex_.next();
    return defined(map, macro.text)->second;
  }

  Lexer lex_;
  std::string file_;
  int dimension_ = 0;
  HmmSet set_;
  std::vector<std::pair<HmmModel, Token>> pending_models_;
  std::map<std::string, int> shared_states_, shared_transitions_;
  std::map<std::string, Eigen::VectorXd> variances_, means_;
  std::map<std::string, Gaussian> mixtures_;
};

void put_vector(std::string& out, const Eigen::VectorXd& v) {
  char buf[32];
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, " %e", v[i]);
    out += buf;
  }
  out += '\n';
}

void put_state(std::string& out, const Gmm& g) {
  char buf[64];
  if (g.size() > 1) {
    std::snprintf(buf, sizeof buf, "<NUMMIXES> %d\n", g.size());
    out += buf;
  }
  for (int m = 0; m < g.size(); ++m) {
    if (g.size() > 1) {
      std::snprintf(buf, sizeof buf, "<MIXTURE> %d %e\n", m + 1, g.weights[m]);
      out += buf;
    }
    const Gaussian& c = g.components[m];
    out += "<MEAN> " + std::to_string(c.mean.size()) + "\n";
    put_vector(out, c.mean);
    out += "<VARIANCE> " + std::to_string(c.variance.size()) + "\n";
    put_vector(out, c.variance);
    std::snprintf(buf, sizeof buf, "<GCONST> %e\n", c.gconst);
    out += buf;
  }
}

void put_transp(std::string& out, const Eigen::MatrixXd& a) {
  out += "<TRANSP> " + std::to_string(a.rows()) + "\n";
  for (Eigen::Index r = 0; r < a.rows(); ++r) put_vector(out, a.row(r).transpose());
}

}  // namespace

HmmSet parse_mmf(std::string_view text, const std::string& file_name) { return Parser(text, file_name).parse(); }

HmmSet read_mmf(const std::filesystem::path& path) {
  return parse_mmf(read_file(path, "the HMM definition file"), path.string());
}

std::string format_mmf(const HmmSet& set) {
  std::string out = "~o\n<STREAMINFO> 1 " + std::to_string(set.dimension()) + "\n<VECSIZE> " +
                    std::to_string(set.dimension()) + "<NULLD><" + set.parameter_kind + "><DIAGC>\n";
  if (set.variance_floor.size() > 0) {
    out += "~v \"varFloor1\"\n<VARIANCE> " + std::to_string(set.variance_floor.size()) + "\n";
    put_vector(out, set.variance_floor);
  }
  for (const TransitionEntry& t : set.transitions()) {
    if (t.macro.empty()) continue;
    out += "~t \"" + t.macro + "\"\n";
    put_transp(out, t.probs);
  }
  for (const StateEntry& s : set.states()) {
    if (s.macro.empty()) continue;
    out += "~s \"" + s.macro + "\"\n";
    put_state(out, s.gmm);
  }
  for (int m = 0; m < set.model_count(); ++m) {
    const HmmModel& model = set.model(m);
    out += "~h \"" + model.name + "\"\n<BEGINHMM>\n<NUMSTATES> " + std::to_string(model.emitting_count() + 2) + "\n";
    for (int i = 0; i < model.emitting_count(); ++i) {
      out += "<STATE> " + std::to_string(i + 2) + "\n";
      const StateEntry& s = set.states()[model.states[i]];
      if (s.macro.empty()) {
        put_state(out, s.gmm);
      } else {
        out += "~s \"" + s.macro + "\"\n";
      }
    }
    const TransitionEntry& t = set.transitions()[model.transition];
    if (t.macro.empty()) {
      put_transp(out, t.probs);
    } else {
      out += "~t \"" + t.macro + "\"\n";
    }
    out += "<ENDHMM>\n";
  }
  return out;
}

void write_mmf(const std::filesystem::path& path, const HmmSet& set) { write_file_atomic(path, format_mmf(set)); }

}  // namespace speechface::hmm

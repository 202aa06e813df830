#include "corpus/corpus.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "core/toml_place.h"
#include "core/error.h"
#include "core/file.h"
#include "core/phones.h"
#include "markers/gaps.h"
#include "markers/head_motion.h"
#include "markers/markers.h"
#include "core/text_fields.h"

namespace speechface::corpus {

namespace fs = std::filesystem;

fs::path Corpus::wav(const std::string& utt) const { return root / "wav" / (utt + ".wav"); }

fs::path Corpus::lab(const std::string& utt) const {
  const fs::path lab = root / "lab" / (utt + ".lab");
  if (fs::exists(lab)) return lab;
  const fs::path textgrid = root / "lab" / (utt + ".TextGrid");
  return fs::exists(textgrid) ? textgrid : lab;
}

fs::path Corpus::markers(const std::string& utt) const {
  for (const char* ext : {".trc", ".c3d", ".csv"}) {
    const fs::path candidate = root / "markers" / (utt + ext);
    if (fs::exists(candidate)) return candidate;
  }
  return root / "markers" / (utt + ".trc");
}

namespace {

FileLoc where(const fs::path& file, const toml::source_region& region) { return toml_place(file, region); }

std::string read_string(const fs::path& file, const toml::node& node, const std::string& key) {
  const auto* value = node.as_string();
  if (!value) throw Error(where(file, node.source()), key + ": expected a string");
  return value->get();
}

std::vector<std::string> read_names(const fs::path& file, const toml::node& node, const std::string& key) {
  const auto* array = node.as_array();
  if (!array) throw Error(where(file, node.source()), key + ": expected an array of strings");
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const toml::node& element : *array) {
    std::string name = read_string(file, element, key + " element");
    if (name.empty()) throw Error(where(file, element.source()), key + ": names must not be empty");
    if (!seen.insert(name).second) throw Error(where(file, element.source()), key + ": '" + name + "' is listed twice");
    names.push_back(std::move(name));
  }
  return names;
}

void read_toml(const fs::path& file, Corpus& corpus) {
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw Error(where(file, e.source()), std::string(e.description()));
  }
  bool has_name = false, has_language = false, has_face = false, has_head = false;
  for (auto&& [key, node] : table) {
    const std::string k(key.str());
    if (k == "name") {
      corpus.name = read_string(file, node, k);
      has_name = true;
    } else if (k == "language") {
      corpus.language = read_string(file, node, k);
      has_language = true;
    } else if (k == "units") {
      corpus.units = read_string(file, node, k);
      if (markers::millimetres_per_unit(corpus.units) == 0)
        throw Error(where(file, node.source()), "units: expected \"mm\", \"cm\" or \"m\"");
    } else if (k == "face_markers") {
      corpus.face_markers = read_names(file, node, k);
      has_face = true;
    } else if (k == "head_markers") {
      corpus.head_markers = read_names(file, node, k);
      has_head = true;
    } else if (k == "silence_phones") {
      corpus.silence_phones = read_names(file, node, k);
    } else if (k == "base_face") {
      corpus.base_face = read_string(file, node, k);
      if (corpus.base_face != "leading-silence")
        throw Error(where(file, node.source()), "base_face: expected \"leading-silence\"");
    } else {
      throw Error(where(file, key.source()),
                  "unknown key '" + k +
                      "': expected name, language, units, face_markers, head_markers, silence_phones or base_face" +
                      did_you_mean(k, {"name", "language", "units", "face_markers", "head_markers", "silence_phones",
                                       "base_face"}));
    }
  }
  const auto require = [&](bool present, const char* key) {
    if (!present) throw Error(FileLoc{file.string()}, std::string("missing key '") + key + "'");
  };
  require(has_name, "name");
  require(has_language, "language");
  require(has_face, "face_markers");
  require(has_head, "head_markers");
  if (corpus.face_markers.empty()) throw Error(FileLoc{file.string()}, "face_markers: expected at least one marker");
  if (corpus.head_markers.size() < 3)
    throw Error(FileLoc{file.string()}, "head_markers: expected 3 or more (a rigid head pose needs 3 points)");
  for (const std::string& head : corpus.head_markers)
    for (const std::string& face : corpus.face_markers)
      if (head == face) throw Error(FileLoc{file.string()}, "'" + head + "' is both a face and a head marker");
}

std::vector<std::string> read_list(const fs::path& file, const Corpus& corpus) {
  std::istringstream in(read_file(file, "the utterance list"));
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string name(text::trim(line));
    if (name.empty() || name.front() == '#') continue;  // blank lines and comments
    const FileLoc at{file.string(), number};
    if (name.find_first_of(" \t/\\") != std::string::npos)
      throw Error(at, "'" + name + "': expected one utterance name a line (no spaces or slashes)");
    if (!seen.insert(name).second) throw Error(at, "utterance '" + name + "' is listed twice");
    const auto require = [&](const fs::path& path, const std::string& what) {
      if (!fs::exists(path))
        throw Error(at, "utterance '" + name + "' has no " + what + " (" + path.string() + ")");
    };
    require(corpus.wav(name), "audio wav/" + name + ".wav");
    require(corpus.lab(name), "labels lab/" + name + ".lab or .TextGrid");
    require(corpus.markers(name), "markers markers/" + name + ".trc, .c3d or .csv");
    names.push_back(name);
  }
  return names;
}

}  // namespace

Corpus load_corpus(const fs::path& dir) {
  if (!fs::is_directory(dir)) fail_in_file(dir, "expected a corpus folder (corpus.toml, wav/, lab/, markers/, train.list)");
  Corpus corpus;
  corpus.root = dir;
  corpus.silence_phones = default_silence_phones();
  const fs::path toml_file = dir / "corpus.toml";
  if (!fs::exists(toml_file)) fail_in_file(toml_file, "missing: every corpus folder describes itself in corpus.toml");
  read_toml(toml_file, corpus);
  const fs::path train = dir / "train.list";
  if (!fs::exists(train)) fail_in_file(train, "missing: the training utterances are listed in train.list");
  corpus.train = read_list(train, corpus);
  if (corpus.train.empty()) fail_in_file(train, "expected at least one training utterance");
  if (fs::exists(dir / "test.list")) corpus.test = read_list(dir / "test.list", corpus);
  return corpus;
}

markers::MarkerData load_stabilised_markers(const Corpus& corpus, const std::string& utt, double max_gap_seconds) {
  const fs::path path = corpus.markers(utt);
  const markers::MarkerData recorded = markers::read_markers(path);
  markers::MarkerData data;
  data.labels = corpus.face_markers;
  data.labels.insert(data.labels.end(), corpus.head_markers.begin(), corpus.head_markers.end());
  data.rate = recorded.rate;
  data.first_frame = recorded.first_frame;
  data.units = recorded.units;
  data.resize(recorded.frames);
  for (int m = 0; m < data.marker_count(); ++m) {
    const int column = recorded.marker_index(data.labels[static_cast<size_t>(m)]);
    if (column < 0) fail_in_file(path, "lacks the corpus.toml marker '" + data.labels[static_cast<size_t>(m)] + "'");
    for (int f = 0; f < data.frames; ++f) data.at(f, m) = recorded.at(f, column);
  }
  // Fill first: a head marker interpolated over a few frames keeps those frames placeable.
  markers::fill_gaps(data, std::max(1, static_cast<int>(std::lround(max_gap_seconds * data.rate))));
  try {
    markers::remove_head_motion(data, corpus.head_markers);
  } catch (const Error& e) {
    fail_in_file(path, e.what());
  }
  return data;
}

}  // namespace speechface::corpus

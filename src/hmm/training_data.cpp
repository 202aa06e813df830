#include "hmm/training_data.h"

#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <fstream>
#include <thread>

#include <toml++/toml.h>

#include "audio/audio.h"
#include "audio/features.h"
#include "core/toml_place.h"
#include "core/error.h"
#include "hmm/labels.h"

namespace speechface::hmm {
namespace fs = std::filesystem;

namespace {

// HTK's convention (what HVite writes and we write): frame t is [t, t+1) x 100000 units.
int htk_frame(int64_t units) { return static_cast<int>((units + 50000) / 100000); }

std::vector<std::string> read_list(const fs::path& path) {
  std::ifstream in(path);
  if (!in) fail_in_file(path, "cannot read the utterance list");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t\r");
    names.push_back(line.substr(b, e - b + 1));
  }
  return names;
}

fs::path first_existing(const fs::path& dir, const std::string& stem, std::initializer_list<const char*> exts) {
  for (const char* e : exts) {
    const fs::path p = dir / (stem + e);
    if (fs::exists(p)) return p;
  }
  return {};
}

}  // namespace

DataFolder find_data(const fs::path& dir, const std::string& list) {
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a folder");
  DataFolder out;
  if (fs::exists(dir / "corpus.toml")) {
    out.corpus = true;
    try {
      const toml::table t = toml::parse_file((dir / "corpus.toml").string());
      if (const auto* sil = t["silence_phones"].as_array()) {
        out.silence_phones.clear();
        for (const auto& v : *sil)
          if (const auto s = v.value<std::string>()) out.silence_phones.push_back(*s);
      }
    } catch (const toml::parse_error& e) {
      throw Error(toml_place(dir / "corpus.toml", e.source()), std::string(e.description()));
    }
    const fs::path list_file = dir / (list + ".list");
    if (fs::exists(list_file)) {
      out.names = read_list(list_file);
    } else {
      for (const auto& e : fs::directory_iterator(dir / "wav"))
        if (e.path().extension() == ".wav") out.names.push_back(e.path().stem().string());
      std::sort(out.names.begin(), out.names.end());
    }
    for (const std::string& n : out.names) {
      const fs::path wav = first_existing(dir / "wav", n, {".wav", ".flac", ".ogg"});
      if (wav.empty()) throw Error((dir / "wav" / (n + ".wav")).string() + ": missing (listed in " + list + ".list)");
      const fs::path lab = first_existing(dir / "lab", n, {".lab", ".TextGrid", ".textgrid", ".txt"});
      if (lab.empty()) throw Error((dir / "lab" / (n + ".lab")).string() + ": missing label file for " + n);
      out.wavs.push_back(wav);
      out.labels.push_back(lab);
    }
  } else if (fs::is_directory(dir / "phones") && fs::is_directory(dir / "wav")) {
    for (const auto& e : fs::directory_iterator(dir / "wav")) {
      if (e.path().extension() != ".wav") continue;
      const std::string n = e.path().stem().string();
      if (fs::exists(dir / "phones" / (n + ".txt"))) out.names.push_back(n);
    }
    std::sort(out.names.begin(), out.names.end());
    for (const std::string& n : out.names) {
      out.wavs.push_back(dir / "wav" / (n + ".wav"));
      out.labels.push_back(dir / "phones" / (n + ".txt"));
    }
  } else {
    throw Error(dir.string() + ": neither a corpus folder (corpus.toml) nor wav/ + phones/ folders");
  }
  if (out.names.empty()) throw Error(dir.string() + ": no utterances found");
  return out;
}

std::vector<TrainingUtterance> load_utterances(const DataFolder& folder, int threads) {
  const std::size_t count = folder.names.size();
  std::vector<TrainingUtterance> out(count);
  parallel_for(count, threads, [&](std::size_t i) {
        TrainingUtterance& u = out[i];
        u.name = folder.names[i];
        u.features = audio::read_features(folder.wavs[i]).features;
        for (const Label& l : read_labels(folder.labels[i])) {
          if (l.state > 0 && !u.phones.empty()) {  // later states of a state-level label
            if (l.end >= 0) u.segments.back().second = htk_frame(l.end);
            continue;
          }
          u.phones.push_back(fold_stress(l.name));
          if (l.start >= 0 && l.end >= 0)
            u.segments.emplace_back(htk_frame(l.start), htk_frame(l.end));
        }
        if (u.phones.empty()) fail_in_file(folder.labels[i], "no phones in the label file");
        if (!u.segments.empty() && u.segments.size() != u.phones.size())
          fail_in_file(folder.labels[i], "some labels have times and some do not");
        if (!u.segments.empty() && u.segments.back().second > u.features.rows() + 1)
          fail_in_file(folder.labels[i], "the labels end at frame " + std::to_string(u.segments.back().second) +
                                             " but the audio " + folder.wavs[i].string() + " has only " +
                                             std::to_string(u.features.rows()) + " frames");
        for (auto& s : u.segments) s.second = std::min(s.second, static_cast<int>(u.features.rows()));
  });
  return out;
}

}  // namespace speechface::hmm

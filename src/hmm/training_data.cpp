#include "hmm/training_data.h"

#include <algorithm>
#include <cstdio>

#include "audio/audio.h"
#include "audio/features.h"
#include "core/error.h"
#include "core/parallel.h"
#include "hmm/labels.h"

namespace speechface::hmm {
namespace fs = std::filesystem;

namespace {

std::string seconds(int64_t units) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", static_cast<double>(units) * 1e-7);
  return text;
}

}  // namespace

void UtteranceFiles::add(std::string name, fs::path wav, fs::path label) {
  names.push_back(std::move(name));
  wavs.push_back(std::move(wav));
  labels.push_back(std::move(label));
}

std::vector<TrainingUtterance> load_utterances(const UtteranceFiles& folder, int threads) {
  const std::size_t count = folder.names.size();
  std::vector<TrainingUtterance> out(count);
  const PauseNames pauses = PauseNames::from_silence_phones(folder.silence_phones);
  parallel_for(count, threads, [&](std::size_t i) {
        TrainingUtterance& u = out[i];
        u.name = folder.names[i];
        u.features = audio::read_features(folder.wavs[i]).features;
        int64_t last_end = 0;
        for (const Label& l : read_labels(folder.labels[i], pauses)) {
          last_end = std::max(last_end, l.end);
          if (l.state > 0 && !u.phones.empty()) {  // later states of a state-level label
            if (l.end >= 0) u.segments.back().second = frame_at_label_time(l.end);
            continue;
          }
          u.phones.push_back(fold_stress(l.name));
          if (l.start >= 0 && l.end >= 0) {
            u.segments.emplace_back(frame_at_label_time(l.start), frame_at_label_time(l.end));
            u.label_starts.push_back(l.start);
          }
        }
        if (u.phones.empty()) fail_in_file(folder.labels[i], "no phones in the label file");
        if (!u.segments.empty() && u.segments.size() != u.phones.size())
          fail_in_file(folder.labels[i], "some labels have times and some do not");
        if (!u.segments.empty() && u.segments.back().second > u.features.rows() + 1)
          fail_in_file(folder.labels[i], "the labels end at " + seconds(last_end) + " s but the audio " +
                                             folder.wavs[i].string() + " has only " +
                                             std::to_string(u.features.rows()) + " frames (" +
                                             seconds(u.features.rows() * int64_t{100000}) + " s)");
        for (auto& s : u.segments) s.second = std::min(s.second, static_cast<int>(u.features.rows()));
  });
  return out;
}

}  // namespace speechface::hmm

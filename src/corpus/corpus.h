// The corpus folder (../shared/design/ARCHITECTURE.md, docs/marker-formats.md):
//   corpus.toml, wav/UTT.wav, lab/UTT.lab (or UTT.TextGrid), markers/UTT.trc (.c3d, .csv),
//   train.list, test.list.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "markers/markers.h"

namespace speechface::corpus {

struct Corpus {
  std::filesystem::path root;
  std::string name, language, units = "mm";
  std::vector<std::string> face_markers, head_markers, silence_phones;
  // How the closed-mouth base face is found: "leading-silence" = the frames inside the
  // leading silence of every training utterance.
  std::string base_face = "leading-silence";
  std::vector<std::string> train, test;  // utterance names, in list order

  std::filesystem::path wav(const std::string& utt) const;
  std::filesystem::path lab(const std::string& utt) const;      // .lab, or .TextGrid if that exists
  std::filesystem::path markers(const std::string& utt) const;  // .trc, .c3d or .csv, whichever exists
};

// Parses corpus.toml (unknown keys are errors, reported as file:line:column) and the
// lists (train.list required, test.list optional); every listed utterance must have its
// wav, label and marker file, else the error names the list file and line.
Corpus load_corpus(const std::filesystem::path& dir);

// An utterance's markers as the face model wants them: the corpus markers only
// (face_markers, then head_markers, in corpus.toml order), gaps up to `max_gap_seconds`
// interpolated, head motion removed. Throws Error naming the file when a corpus marker
// is missing from it.
markers::MarkerData load_stabilised_markers(const Corpus& corpus, const std::string& utt, double max_gap_seconds = 0.1);

}  // namespace speechface::corpus

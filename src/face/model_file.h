// The face part of a model folder: MODEL/face.json (docs/model-format.md), everything face
// synthesis needs: the PCA face model, the visemes and the V / SV / PSV tables with counts.
// MODEL/ also holds the HMM files (docs/hmm-format.md), written by the hmm module.
#pragma once
#include <filesystem>
#include <string>

#include "face/cross_validation.h"
#include "face/lip_closure.h"
#include "face/mapping.h"
#include "face/pca.h"
#include "face/synthesis.h"

namespace speechface::face {

inline constexpr const char* kFaceFormat = "speechface-face";
inline constexpr int kFaceFormatVersion = 1;
inline constexpr const char* kFaceFileName = "face.json";

struct FaceModelFile {
  PcaFaceBasis pca;
  MappingTables tables;
  double frame_rate = 100;   // Hz of the state path / parameter stream the tables expect
  std::string units = "mm";  // of the marker coordinates
  int pca_subsample = 10;
  int training_utterances = 0;
  long training_frames = 0;  // 100 Hz frames the tables were learned from
  // The method chosen by cross-validation inside the training set, with the CV table
  // (face.json "selection"; absent in models trained before it: method stays empty).
  MethodSelection selection;
  // Lips closed on the phones that close them (face.json "closure", optional; face/lip_closure.h).
  LipClosure closure;
};

// Writes MODEL/face.json atomically (creating MODEL/); never leaves a half-written file.
void write_face_model(const std::filesystem::path& model_dir, const FaceModelFile& model);
// Reads and validates MODEL/face.json; throws Error naming the file and the field at fault.
FaceModelFile read_face_model(const std::filesystem::path& model_dir);
// What the model synthesises with unless told otherwise: its cross-validated method, else
// kFallbackMethod (models trained before the selection).
Method default_method(const FaceModelFile& model);

// A few human-readable lines: markers, components and contributions, visemes, table sizes,
// training counts (what `speechface model info` prints).
std::string summarize(const FaceModelFile& model);

// The same, on text (what the files hold); `source` names the text in error messages.
std::string face_model_to_json(const FaceModelFile& model);
FaceModelFile face_model_from_json(const std::string& text, const std::string& source);

}  // namespace speechface::face

// A trained phone recogniser as one folder a user can keep and inspect
// (docs/hmm-format.md): MODEL/hmmdefs.mmf (HTK MMF), MODEL/phones.list (HTK HMM list),
// MODEL/bigram.json (phone bigram + tuned LM scale / insertion penalty), MODEL/info.json
// (how it was trained), MODEL/boundaries.json (the phone-start offsets learnt from timed
// labels, when the training data had any; hmm/boundary_offsets.h). And the recipe that makes one from training utterances.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hmm/bigram.h"
#include "hmm/boundary_offsets.h"
#include "hmm/decode.h"
#include "hmm/hmm_set.h"
#include "hmm/train.h"

namespace speechface::hmm {

struct PhoneModel {
  HmmSet hmms;
  PhoneBigram bigram;
  DecodeOptions decode;
  nlohmann::json info = nlohmann::json::object();
  BoundaryOffsets boundaries;  // empty when the training labels had no times
};

inline constexpr const char* kBoundaryOffsetsFile = "boundaries.json";

void save_phone_model(const std::filesystem::path& dir, const PhoneModel& model);  // each file atomic
PhoneModel load_phone_model(const std::filesystem::path& dir);  // Errors name the file

// A model folder may hold a second phone model, MODEL/many-voices/ (a `hmm train` folder over
// the same phones and states, trained on many speakers: issue 34). The folder's own HMMs stay
// the ones anything indexed by their states was trained through (the face tables), and keep
// the voices they know best; a recording they hear worse than the many voices' HMMs do is
// recognised and aligned with those (hearing_model). Keyed by phone and state number, a
// state of either model means the same thing to the tables.
inline constexpr const char* kManyVoicesFolder = "many-voices";
// MODEL/many-voices when it exists, checked to have `own`'s phones with as many states each
// (an Error naming the folder otherwise); empty when there is none.
std::optional<PhoneModel> load_many_voices(const std::filesystem::path& dir, const PhoneModel& own);
// The check load_many_voices makes: an Error naming `other_dir` unless `other` has `own`'s
// phones, states per phone, silence and feature size.
void check_same_states(const PhoneModel& own, const PhoneModel& other, const std::filesystem::path& other_dir);

// How well `model` hears `features`: the acoustic log-likelihood per frame of its free
// recognition's best path (`path`, or decoded here; state output densities only: the bigram,
// its scale and the insertion penalty differ between models and say nothing about the voice).
double heard_log_likelihood(const PhoneModel& model, const Eigen::MatrixXf& features, const DecodedPath* path = nullptr);

// `own`, or `other` when it hears `features` better: the speaker-cluster choice of classic
// recognisers (male/female models picked by likelihood), with no threshold to tune. The
// free recognitions the choice was made on come with it, so what recognises the recording
// afterwards (the script check, speaker adaptation, the own HMMs' realignment) need not
// decode it again. With one set (no `other`, or no frames) nothing is decoded.
struct Hearing {
  const PhoneModel* model = nullptr;  // the set that hears the recording best
  std::optional<DecodedPath> heard;   // `model`'s unadapted free recognition
  std::optional<DecodedPath> own;     // `own`'s (the same path as `heard` when `model` is `own`)
};
Hearing hear(const PhoneModel& own, const std::optional<PhoneModel>& other, const Eigen::MatrixXf& features);
const PhoneModel& hearing_model(const PhoneModel& own, const std::optional<PhoneModel>& other,
                                const Eigen::MatrixXf& features);

struct RecipeOptions {
  TrainingOptions training;
  // Every k-th utterance (k = 1 / fraction) is held out to tune the LM scale and the
  // insertion penalty, then joins the rest for the last re-estimation passes.
  double heldout_fraction = 0.1;
  std::vector<double> lm_scales{2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0};
  std::vector<double> insertion_penalties{-10.0, -5.0, 0.0, 2.5, 5.0, 7.5, 10.0, 15.0};
  int final_iterations = 2;
  // Instead of the final passes, retrain from scratch on all utterances after tuning
  // (the tuned LM scale / penalty carry over): more data for every split, twice the time.
  bool retrain_on_all = false;
  std::function<void(const std::string&)> log;  // progress lines
  // Called once with the tuned model and the held-out utterances it was not trained on,
  // before they join the training (e.g. to calibrate what unseen speech scores).
  std::function<void(const PhoneModel&, const std::vector<TrainingUtterance>&)> on_heldout;
};

// The whole thing: HMMs (train_hmms), bigram from forced alignments of the training
// data, decoder tuned on the held-out part (%Acc, HResults style), boundary offsets from
// the training utterances with times (fit_boundary_offsets).
PhoneModel train_phone_model(const std::vector<TrainingUtterance>& data, const RecipeOptions& options);

// How many progress reports train_phone_model makes on `data` (for a progress bar).
int recipe_steps(const std::vector<TrainingUtterance>& data, const RecipeOptions& options);

// Model names of the best path through each utterance's transcript (with the optional
// silences the aligner chose): what the bigram is counted from.
std::vector<std::vector<int>> aligned_model_sequences(const HmmSet& set, const std::vector<TrainingUtterance>& data,
                                                      int threads);

// Phone accuracy (HResults %Acc: silences ignored, stress folded) of recognising `data`.
double phone_accuracy(const HmmSet& set, const PhoneBigram& bigram, const std::vector<TrainingUtterance>& data,
                      const DecodeOptions& options, int threads);

}  // namespace speechface::hmm

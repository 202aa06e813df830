#include "face/model_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "face/test_corpus.h"
#include "testing.h"

namespace speechface::face {
namespace {

FaceModelFile small_model() {
  test::SyntheticOptions o;
  o.train_utterances = 30;
  o.test_utterances = 0;
  o.coarticulation = 0.5;
  FaceTrainOptions options;
  options.marker_names = {"m1", "m2", "m3", "m4", "m5", "m6"};
  return train_face_model(test::make_synthetic_corpus(o).train, options);
}

void expect_same(const FaceModelFile& a, const FaceModelFile& b) {
  EXPECT_EQ(a.pca.base, b.pca.base);
  EXPECT_EQ(a.pca.components, b.pca.components);
  EXPECT_EQ(a.pca.eigenvalues, b.pca.eigenvalues);
  EXPECT_EQ(a.pca.contribution, b.pca.contribution);
  EXPECT_EQ(a.pca.weight_min, b.pca.weight_min);
  EXPECT_EQ(a.pca.weight_max, b.pca.weight_max);
  EXPECT_EQ(a.pca.marker_names, b.pca.marker_names);
  EXPECT_EQ(a.pca.training_frames, b.pca.training_frames);
  EXPECT_EQ(a.tables.components, b.tables.components);
  EXPECT_EQ(a.tables.visemes.rule, b.tables.visemes.rule);
  EXPECT_EQ(a.tables.visemes.thresholds, b.tables.visemes.thresholds);
  EXPECT_EQ(a.tables.visemes.pca1_mean, b.tables.visemes.pca1_mean);
  EXPECT_EQ(a.tables.visemes.of_state, b.tables.visemes.of_state);
  EXPECT_EQ(a.tables.silence_phones, b.tables.silence_phones);
  EXPECT_EQ(a.tables.silence, b.tables.silence);
  EXPECT_EQ(a.tables.min_count, b.tables.min_count);
  EXPECT_EQ(a.tables.shrinkage, b.tables.shrinkage);
  EXPECT_EQ(a.tables.method_shrinkage, b.tables.method_shrinkage);
  EXPECT_TRUE(a.tables.v == b.tables.v);
  EXPECT_TRUE(a.tables.sv == b.tables.sv);
  EXPECT_TRUE(a.tables.psv == b.tables.psv);
  EXPECT_TRUE(a.tables.fallback == b.tables.fallback);
  EXPECT_EQ(a.frame_rate, b.frame_rate);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.pca_subsample, b.pca_subsample);
  EXPECT_EQ(a.training_utterances, b.training_utterances);
  EXPECT_EQ(a.training_frames, b.training_frames);
  EXPECT_EQ(a.closure, b.closure);
}

TEST(ModelFile, RoundTripsExactly) {
  testing::TempDir dir;
  FaceModelFile model = small_model();
  ASSERT_GT(model.tables.psv.size(), 20u);
  model.tables.shrinkage = 10;  // as cross-validation leaves them (face train)
  model.tables.method_shrinkage = {{"psv-map", 30.0}, {"sv-map", 10.0}, {"psv-map-mlpg", 3.0}};
  ASSERT_EQ(model.tables.psv.begin()->second.generation_mean.size(), 3 * model.tables.components);  // MGE means travel too
  // And a lip closure, on a face whose first two markers are the lips.
  model.pca.marker_names[0] = "lip_upper", model.pca.marker_names[1] = "lip_lower";
  model.closure.phones = {"B", "M", "P"};
  model.closure.opening_mm = -0.031;
  model.closure.taper_frames = 8;
  model.closure.folds = 5;
  model.closure.candidates = {{-1, 0.589, 0.887}, {0, 0.5888, 0.851}, {8, 0.5887, 0.792}};
  write_face_model(dir.path() / "MODEL", model);
  const FaceModelFile back = read_face_model(dir.path() / "MODEL");
  expect_same(model, back);
  // Writing what was read gives the same bytes.
  EXPECT_EQ(face_model_to_json(back), face_model_to_json(model));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "MODEL"))
    EXPECT_FALSE(is_partial_output(entry.path())) << entry.path();
}

TEST(ModelFile, HeaderAndCounts) {
  const nlohmann::json j = nlohmann::json::parse(face_model_to_json(small_model()));
  EXPECT_EQ(j["format"], "speechface-face");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["pca"]["components"].size(), 5u);
  EXPECT_EQ(j["markers"].size(), 6u);
  long frames = 0;
  for (const auto& row : j["mapping"]["v"]) frames += row["count"].get<long>();
  EXPECT_EQ(frames, j["training"]["frames"].get<long>());
  EXPECT_TRUE(j["mapping"]["psv"][0].contains("prev"));
}

TEST(ModelFile, SummaryNamesTheEssentials) {
  const FaceModelFile model = small_model();
  const std::string s = summarize(model);
  EXPECT_NE(s.find("markers         6 (m1 m2 m3 m4 m5 m6)"), std::string::npos) << s;
  EXPECT_NE(s.find("components      5"), std::string::npos) << s;
  EXPECT_NE(s.find("HMM-PSV"), std::string::npos) << s;
  EXPECT_NE(s.find(std::to_string(model.tables.psv.size()) + " contexts seen"), std::string::npos) << s;
  EXPECT_NE(s.find("phones          10 (silence"), std::string::npos) << s;
}

std::string error_of(const std::function<void(nlohmann::json&)>& damage) {
  nlohmann::json j = nlohmann::json::parse(face_model_to_json(small_model()));
  damage(j);
  try {
    face_model_from_json(j.dump(), "MODEL/face.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ModelFile, BadFilesSayWhereAndWhat) {
  EXPECT_EQ(error_of([](nlohmann::json& j) { j["format"] = "speechface-hmm"; }).rfind("MODEL/face.json: format: expected", 0), 0u);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["version"] = 2; }).find("version 2"), std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["pca"].erase("base"); }).find("pca.base: missing"), std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["pca"]["components"][2].erase(0); })
                .find("pca.components[2]: expected 18 numbers, got 17"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["pca"]["components"][1][0] = 5.0; }).find("orthonormal"), std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["mapping"]["psv"][3]["prev"] = 3; }).find("mapping.psv[3].prev"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["mapping"]["sv"][0]["variance"][1] = 0.0; }).find("positive variances"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["mapping"]["v"].push_back(j["mapping"]["v"][0]); }).find("twice"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["visemes"]["states"][0]["class"] = (j["visemes"]["states"][0]["class"].get<int>() + 1) % 3; })
                .find("visemes.states[0].class"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["markers"].push_back("extra"); }).find("markers: expected 6 names"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["mapping"]["method_shrinkage"] = {{"psv", 10.0}}; })
                .find("mapping.method_shrinkage.psv: expected a *-map method"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["mapping"]["method_shrinkage"] = {{"sv-map", -1.0}}; })
                .find("mapping.method_shrinkage.sv-map: expected a number >= 0"),
            std::string::npos);
  // A lip closure needs lips to close (this face's markers are m1..m6), and its table its fields.
  const nlohmann::json closure = {{"phones", {"M"}}, {"opening_mm", 0.0}, {"taper_frames", 2}, {"folds", 5},
                                  {"candidates", nlohmann::json::array({{{"taper_frames", -1}, {"error_mm", 0.5}, {"closure_mm", 0.9}}})}};
  EXPECT_NE(error_of([&](nlohmann::json& j) { j["closure"] = closure; })
                .find("closure.phones: the face model has no lip_upper and lip_lower markers"),
            std::string::npos);
  EXPECT_NE(error_of([&](nlohmann::json& j) {
              j["closure"] = closure;
              j["closure"]["candidates"][0]["taper_frames"] = -2;
            }).find("closure.candidates[0].taper_frames: expected an integer in [-1, 1000]"),
            std::string::npos);

  try {
    face_model_from_json("{\"format\": ", "MODEL/face.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MODEL/face.json: not valid JSON (at byte"), std::string::npos) << e.what();
  }
  testing::TempDir dir;
  EXPECT_THROW(read_face_model(dir.path()), Error);
  // Issue 19: a number beyond a double's range was an "internal error" naming nothing.
  std::string text = face_model_to_json(small_model());
  text.replace(text.find("\"frame_rate\": 100"), 18, "\"frame_rate\": 1e999999");
  try {
    face_model_from_json(text, "MODEL/face.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MODEL/face.json: not"), std::string::npos) << e.what();
  }
  // Eigenvalues out of order and a contribution that does not match them (issue 19).
  EXPECT_NE(error_of([](nlohmann::json& j) {
              auto& e = j["pca"]["eigenvalues"];
              std::swap(e[0], e[1]);
            }).find("pca.eigenvalues[1]: expected eigenvalues in descending order"),
            std::string::npos);
  EXPECT_NE(error_of([](nlohmann::json& j) { j["pca"]["contribution"][0] = 0.9999; }).find("pca.contribution[0]: does not match"),
            std::string::npos);
  // The selection, when present, must name a method that exists.
  EXPECT_NE(error_of([](nlohmann::json& j) { j["selection"] = {{"method", "psv-magic"}}; }).find("selection.method"),
            std::string::npos);
}

}  // namespace
}  // namespace speechface::face

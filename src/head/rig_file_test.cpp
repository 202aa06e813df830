#include "head/rig_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "testing.h"

namespace speechface::head {
namespace {
namespace fs = std::filesystem;

// The shipped rig, copied and damaged one field at a time (issue 19's rig.json findings).
class RigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::copy(fs::path(SPEECHFACE_SOURCE_DIR) / "assets/head/rig", dir_.path() / "rig", fs::copy_options::recursive);
    std::ifstream in(dir_.path() / "rig/rig.json");
    original_ = nlohmann::json::parse(in);
  }
  std::string error_after(const std::function<void(nlohmann::json&)>& damage) {
    nlohmann::json j = original_;
    damage(j);
    std::ofstream(dir_.path() / "rig/rig.json") << j.dump();
    return testing::error_message([&] { read_rig(dir_.path() / "rig/rig.json"); });
  }
  testing::TempDir dir_;
  nlohmann::json original_;
};

TEST_F(RigFile, TheShippedRigReads) { EXPECT_EQ(error_after([](nlohmann::json&) {}), "(no error)"); }

TEST_F(RigFile, NonsenseIsRefusedNamingTheFileAndTheField) {
  struct Case {
    std::function<void(nlohmann::json&)> damage;
    const char* says;
  } cases[] = {
      {[](nlohmann::json& j) { j["units"] = "furlong"; }, "units \"furlong\""},
      {[](nlohmann::json& j) { j["parts"][0]["max_level"] = -1; }, "max_level must be in [0, 4]"},
      {[](nlohmann::json& j) { j["targets"][0]["vertices"][0] = 3.5; }, "target vertices: expected an integer"},
      {[](nlohmann::json& j) { j["weight_max"][0] = 1e39; }, "weight_max: expected finite numbers"},
      {[](nlohmann::json& j) { j["jaw"]["pivot"][1] = 1e39; }, "jaw pivot: expected finite numbers"},
      // A shared rig must not make the reader open files outside its folder (or a device).
      {[](nlohmann::json& j) { j["cage"] = "/dev/zero"; }, "\"cage\" must name a file in the rig's folder"},
      {[](nlohmann::json& j) { j["cage"] = "../head.obj"; }, "\"cage\" must name a file in the rig's folder"},
  };
  for (const Case& c : cases) {
    const std::string m = error_after(c.damage);
    EXPECT_NE(m.find("rig.json"), std::string::npos) << m;
    EXPECT_NE(m.find(c.says), std::string::npos) << m;
  }
}

TEST_F(RigFile, AFolderGivenAsTheRigFileIsAClearError) {
  const std::string m = testing::error_message([&] { read_rig(dir_.path() / "rig"); });
  EXPECT_NE(m.find("it is a folder, expected a file"), std::string::npos) << m;
}

}  // namespace
}  // namespace speechface::head

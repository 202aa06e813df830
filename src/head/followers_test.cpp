#include "head/followers.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "testing.h"

namespace speechface::head {
namespace {

// Vertex 3 follows 0 and 1 half each; vertex 4 follows 2 alone.
const std::vector<Follower> kFollowers = {{3, {0, 1, 1}, {0.5f, 0.5f, 0.0f}}, {4, {2, 2, 2}, {1.0f, 0.0f, 0.0f}}};

TEST(Followers, AFollowerMovesByTheWeightedDeltasOfWhatItFollows) {
  std::vector<int> vertices = {0, 1};
  std::vector<Eigen::Vector3f> deltas = {Eigen::Vector3f(2, 0, 0), Eigen::Vector3f(0, 4, 0)};
  spread_to_followers(vertices, deltas, kFollowers);
  ASSERT_EQ(vertices, (std::vector<int>{0, 1, 3})) << "vertex 4 follows 2, which does not move";
  EXPECT_TRUE(deltas[2].isApprox(Eigen::Vector3f(1, 2, 0)));
  // A shape that already moved a follower gets the followed motion instead.
  std::vector<int> again = {0, 3};
  std::vector<Eigen::Vector3f> moved = {Eigen::Vector3f(2, 0, 0), Eigen::Vector3f(9, 9, 9)};
  spread_to_followers(again, moved, kFollowers);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_TRUE(moved[1].isApprox(Eigen::Vector3f(1, 0, 0)));
}

TEST(Followers, TheFileRoundTripsAndBadOnesAreErrorsNamingIt) {
  testing::TempDir dir;
  write_followers(dir.path() / "followers.json", kFollowers);
  const std::vector<Follower> back = read_followers(dir.path() / "followers.json", 5);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].vertex, 3);
  EXPECT_EQ(back[0].of[1], 1);
  EXPECT_FLOAT_EQ(back[0].weights[0], 0.5f);
  EXPECT_THROW(read_followers(dir.path() / "followers.json", 4), Error) << "vertex 4 is outside a 4-vertex mesh";
  const std::pair<const char*, const char*> bad[] = {
      {"{\"format\": \"speechface-followers\", \"version\": 1, \"followers\": [[3, 0, 1]]}", "[vertex, a, b, c"},
      {"{\"format\": \"speechface-followers\", \"version\": 1, \"followers\": [[3, 0, 1, 2, 1, 0, 0], [0, 3, 3, 3, 1, 0, 0]]}",
       "follows a follower"},
      {"{\"format\": \"speechface-followers\", \"version\": 1, \"followers\": [[3, 0, 1, 2, 1e9, 0, 0]]}", "finite"},
      {"{\"format\": \"other\"}", "format"}};
  for (const auto& [text, expected] : bad) {
    std::ofstream(dir.path() / "bad.json") << text;
    try {
      read_followers(dir.path() / "bad.json", 5);
      ADD_FAILURE() << "accepted " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace speechface::head

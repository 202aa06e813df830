// Vertices that follow the skin: a proxy (eyebrows, eyelashes: MakeHuman's .mhclo binding)
// whose every vertex is a fixed weighted sum of three skin vertices plus an offset, so it
// moves by the same sum of their deltas under any shape. On disk: followers.json beside a
// head mesh (written by `head make`, read by `rig build`, which spreads the difference
// shapes onto them).
#pragma once
#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <vector>

namespace speechface::head {

struct Follower {
  int vertex = -1;                 // the follower
  std::array<int, 3> of{};         // the vertices it follows
  std::array<float, 3> weights{};  // its delta = sum_k weights[k] * delta[of[k]]
};

// `vertex_count` bounds every index; a follower may not follow a follower. Errors name the file.
std::vector<Follower> read_followers(const std::filesystem::path& path, int vertex_count);
void write_followers(const std::filesystem::path& path, const std::vector<Follower>& followers);

// A sparse shape (vertices, deltas) with the followers' deltas added (or replaced, where the
// shape already moved a follower): a follower none of whose vertices moves stays out.
void spread_to_followers(std::vector<int>& vertices, std::vector<Eigen::Vector3f>& deltas,
                         const std::vector<Follower>& followers);

}  // namespace speechface::head

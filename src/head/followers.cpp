#include "head/followers.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_header.h"
#include "core/file.h"

namespace speechface::head {

namespace {
constexpr const char* kFormat = "speechface-followers";
using nlohmann::json;
}  // namespace

std::vector<Follower> read_followers(const std::filesystem::path& path, int vertex_count) {
  json j;
  try {
    j = json::parse(read_file(path, "the followers file"));
  } catch (const json::exception& e) {
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
  std::vector<Follower> out;
  try {
    check_json_header(path, j, kFormat, 1);
    for (const json& f : j.at("followers")) {
      // [vertex, a, b, c, wa, wb, wc]
      if (!f.is_array() || f.size() != 7) fail_in_file(path, "a follower is [vertex, a, b, c, wa, wb, wc], got " + f.dump());
      Follower follower;
      for (size_t k = 0; k < 4; ++k) {
        if (!f[k].is_number_integer() || f[k].get<long long>() < 0 || f[k].get<long long>() >= vertex_count)
          fail_in_file(path, "follower " + f.dump() + ": vertex indices must lie in 0.." + std::to_string(vertex_count - 1));
        (k == 0 ? follower.vertex : follower.of[k - 1]) = f[k].get<int>();
      }
      for (size_t k = 0; k < 3; ++k) {
        if (!f[4 + k].is_number() || !(std::abs(f[4 + k].get<double>()) <= 10.0))
          fail_in_file(path, "follower " + f.dump() + ": weights must be finite numbers within +-10");
        follower.weights[k] = f[4 + k].get<float>();
      }
      out.push_back(follower);
    }
  } catch (const json::exception& e) {
    fail_in_file(path, std::string("malformed followers file: ") + e.what());
  }
  std::set<int> followers;
  for (const Follower& f : out)
    if (!followers.insert(f.vertex).second) fail_in_file(path, "vertex " + std::to_string(f.vertex) + " follows twice");
  for (const Follower& f : out)
    for (int v : f.of)
      if (followers.count(v)) fail_in_file(path, "vertex " + std::to_string(f.vertex) + " follows a follower (" + std::to_string(v) + ")");
  return out;
}

void write_followers(const std::filesystem::path& path, const std::vector<Follower>& followers) {
  std::string text = std::string("{\"format\": \"") + kFormat + "\", \"version\": 1, \"followers\": [\n";
  for (size_t i = 0; i < followers.size(); ++i) {
    const Follower& f = followers[i];
    const json line = {f.vertex, f.of[0], f.of[1], f.of[2], f.weights[0], f.weights[1], f.weights[2]};
    text += line.dump() + (i + 1 < followers.size() ? ",\n" : "\n");
  }
  write_file_atomic(path, text + "]}\n");
}

void spread_to_followers(std::vector<int>& vertices, std::vector<Eigen::Vector3f>& deltas,
                         const std::vector<Follower>& followers) {
  std::map<int, size_t> slot;
  for (size_t k = 0; k < vertices.size(); ++k) slot[vertices[k]] = k;
  std::map<int, Eigen::Vector3f> added;
  for (const Follower& f : followers) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    bool moves = false;
    for (size_t k = 0; k < 3; ++k)
      if (const auto it = slot.find(f.of[k]); it != slot.end()) {
        d += f.weights[k] * deltas[it->second];
        moves = true;
      }
    if (moves) added[f.vertex] = d;
  }
  for (const auto& [v, d] : added) {
    if (const auto it = slot.find(v); it != slot.end()) {
      deltas[it->second] = d;
    } else {
      vertices.push_back(v);
      deltas.push_back(d);
    }
  }
}

}  // namespace speechface::head

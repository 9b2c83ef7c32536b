#pragma once
// Helpers shared by the geometry unit tests (header only; tests/CMakeLists.txt globs only *.cpp).

#include "geometry/mesh.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace geometry_test {

// A fresh directory under the system temporary directory, removed (with its content) at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("inflate_geometry_" + tag + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// How often each directed edge occurs.
inline std::map<std::pair<int, int>, int> directed_edge_counts(const geometry::Mesh& mesh) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++count[{t[k], t[(k + 1) % 3]}];
  return count;
}

// Closed, conforming, consistently oriented: every directed edge occurs exactly once and its
// reverse occurs too (so each undirected edge is shared by exactly two triangles).
inline bool is_closed_and_consistent(const geometry::Mesh& mesh, std::string* why = nullptr) {
  const auto count = directed_edge_counts(mesh);
  for (const auto& [e, c] : count) {
    if (c != 1) {
      if (why) *why = "directed edge (" + std::to_string(e.first) + "," + std::to_string(e.second) +
                      ") occurs " + std::to_string(c) + " times";
      return false;
    }
    if (!count.count({e.second, e.first})) {
      if (why) *why = "edge (" + std::to_string(e.first) + "," + std::to_string(e.second) +
                      ") has only one triangle";
      return false;
    }
  }
  return true;
}

inline Eigen::Vector3d normal(const geometry::Mesh& mesh, int t) {  // |n| = 2 area
  const auto& tri = mesh.triangles[t];
  const auto& x = mesh.positions;
  return (x[tri[1]] - x[tri[0]]).cross(x[tri[2]] - x[tri[0]]);
}

inline Eigen::Vector3d centroid(const geometry::Mesh& mesh, int t) {
  const auto& tri = mesh.triangles[t];
  return (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
}

// Nodes used by the given triangles, sorted unique.
inline std::vector<int> nodes_of(const geometry::Mesh& mesh, const std::vector<int>& triangles) {
  std::set<int> s;
  for (int t : triangles)
    for (int v : mesh.triangles[t]) s.insert(v);
  return {s.begin(), s.end()};
}

inline int euler_characteristic(const geometry::Mesh& mesh) {
  return mesh.num_nodes() - static_cast<int>(geometry::unique_edges(mesh).size()) +
         mesh.num_triangles();
}

// Whether every node is used by some triangle.
inline bool all_nodes_used(const geometry::Mesh& mesh) {
  std::vector<char> used(mesh.num_nodes(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  return std::all_of(used.begin(), used.end(), [](char c) { return c != 0; });
}

inline bool is_sorted_unique(const std::vector<int>& v) {
  return std::adjacent_find(v.begin(), v.end(), [](int a, int b) { return a >= b; }) == v.end();
}

}  // namespace geometry_test

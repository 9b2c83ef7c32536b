#include "geometry/renumber.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

namespace geometry {

namespace {

// Skilling, "Programming the Hilbert curve" (AIP Conf. Proc. 707, 2004): axes -> transposed
// Hilbert index, b bits per axis, 3 axes.
std::uint64_t hilbert_key(std::uint32_t X[3], int b) {
  const std::uint32_t M = 1u << (b - 1);
  for (std::uint32_t Q = M; Q > 1; Q >>= 1) {
    const std::uint32_t P = Q - 1;
    for (int i = 0; i < 3; ++i) {
      if (X[i] & Q) {
        X[0] ^= P;
      } else {
        const std::uint32_t t = (X[0] ^ X[i]) & P;
        X[0] ^= t;
        X[i] ^= t;
      }
    }
  }
  for (int i = 1; i < 3; ++i) X[i] ^= X[i - 1];
  std::uint32_t t = 0;
  for (std::uint32_t Q = M; Q > 1; Q >>= 1)
    if (X[2] & Q) t ^= Q - 1;
  for (int i = 0; i < 3; ++i) X[i] ^= t;
  std::uint64_t key = 0;
  for (int bit = b - 1; bit >= 0; --bit)
    for (int i = 0; i < 3; ++i) key = (key << 1) | ((X[i] >> bit) & 1u);
  return key;
}

std::vector<int> inverse(const std::vector<int>& p) {
  std::vector<int> q(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) q[p[i]] = static_cast<int>(i);
  return q;
}

// Per-item data (`width` values per item) from solver order to user order: item i goes to
// user_index[i]. Every item must be covered (a short numbering would leave zeros behind).
std::vector<double> to_user_order(const std::vector<double>& solver, int width, const std::vector<int>& user_index,
                                  const char* what) {
  if (solver.size() != static_cast<std::size_t>(width) * user_index.size())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(solver.size()) + " values for " +
                                std::to_string(user_index.size()) + " items of width " + std::to_string(width));
  std::vector<double> u(solver.size());
  for (std::size_t i = 0; i < user_index.size(); ++i)
    for (int c = 0; c < width; ++c) u[width * user_index[i] + c] = solver[width * i + c];
  return u;
}

}  // namespace

Numbering hilbert_numbering(const Mesh& mesh) {
  const int n = mesh.num_nodes();
  Numbering num;
  if (n == 0) return num;
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
  constexpr int bits = 21;
  const double scale = ((1u << bits) - 1) / extent;  // one cube: the curve keeps the aspect ratio
  std::vector<std::uint64_t> key(n);
  for (int i = 0; i < n; ++i) {
    std::uint32_t X[3];
    for (int c = 0; c < 3; ++c) X[c] = static_cast<std::uint32_t>((mesh.positions[i][c] - lo[c]) * scale);
    key[i] = hilbert_key(X, bits);
  }
  num.user_node.resize(n);
  std::iota(num.user_node.begin(), num.user_node.end(), 0);
  std::stable_sort(num.user_node.begin(), num.user_node.end(), [&](int a, int b) { return key[a] < key[b]; });
  num.solver_node = inverse(num.user_node);

  const int m = mesh.num_triangles();
  std::vector<std::array<int, 3>> sorted(m);
  for (int t = 0; t < m; ++t) {
    for (int k = 0; k < 3; ++k) sorted[t][k] = num.solver_node[mesh.triangles[t][k]];
    std::sort(sorted[t].begin(), sorted[t].end());
  }
  num.user_triangle.resize(m);
  std::iota(num.user_triangle.begin(), num.user_triangle.end(), 0);
  std::stable_sort(num.user_triangle.begin(), num.user_triangle.end(),
                   [&](int a, int b) { return sorted[a] < sorted[b]; });
  num.solver_triangle = inverse(num.user_triangle);
  // Nodes by first touch in that triangle order (nodes of no triangle after them, in curve
  // order): a sweep over the triangles meets new nodes in increasing index, so the positions it
  // gathers and the forces it scatters advance through memory as a stream that the hardware
  // prefetches (the gmsh disc at 3e5 triangles: 4.1 ms per Green force against 5.1-5.9 ms with
  // the curve's own node order, 3.5 ms on a row-major structured sheet; papers/benchmarks.md).
  std::vector<int> by_touch;
  by_touch.reserve(n);
  std::vector<char> seen(n, 0);
  for (int t : num.user_triangle)
    for (int u : mesh.triangles[t])
      if (!seen[u]) seen[u] = 1, by_touch.push_back(u);
  for (int u : num.user_node)
    if (!seen[u]) by_touch.push_back(u);
  num.user_node = std::move(by_touch);
  num.solver_node = inverse(num.user_node);
  return num;
}

void append_nodes(Numbering& num, int total_nodes) {
  if (num.identity()) return;
  if (total_nodes < static_cast<int>(num.user_node.size()))
    throw std::invalid_argument("append_nodes: fewer nodes than the numbering holds");
  for (int i = static_cast<int>(num.user_node.size()); i < total_nodes; ++i) {
    num.user_node.push_back(i);
    num.solver_node.push_back(i);
  }
}

Mesh renumbered(const Mesh& mesh, const Numbering& num) {
  if (num.identity()) return mesh;
  if (static_cast<int>(num.user_node.size()) != mesh.num_nodes() ||
      static_cast<int>(num.user_triangle.size()) != mesh.num_triangles())
    throw std::invalid_argument("renumbered: the numbering does not fit the mesh");
  Mesh r;
  r.positions = to_solver_order(mesh.positions, num);
  r.triangles.resize(mesh.triangles.size());
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) r.triangles[t][k] = num.solver_node[mesh.triangles[num.user_triangle[t]][k]];
  auto nodes = [&](std::vector<int> v) {
    for (int& i : v) i = num.solver_node[i];
    std::sort(v.begin(), v.end());
    return v;
  };
  auto tris = [&](std::vector<int> v) {
    for (int& t : v) t = num.solver_triangle[t];
    std::sort(v.begin(), v.end());
    return v;
  };
  for (const auto& [name, g] : mesh.node_groups) r.node_groups[name] = nodes(g);
  for (const auto& [name, g] : mesh.element_groups) r.element_groups[name] = tris(g);
  for (const auto& [name, edges] : mesh.boundary_curves) {
    std::vector<std::array<int, 2>> e = edges;  // order kept (chains stay chains)
    for (auto& a : e) a = {num.solver_node[a[0]], num.solver_node[a[1]]};
    r.boundary_curves[name] = std::move(e);
  }
  for (const auto& [name, c] : mesh.compartments) {
    Compartment rc;
    std::vector<std::pair<int, int>> ts;
    for (std::size_t k = 0; k < c.triangles.size(); ++k) ts.emplace_back(num.solver_triangle[c.triangles[k]], c.sign[k]);
    std::sort(ts.begin(), ts.end());
    for (const auto& [t, s] : ts) rc.triangles.push_back(t), rc.sign.push_back(s);
    rc.lids = c.lids;
    rc.lid_sign = c.lid_sign;
    r.compartments[name] = std::move(rc);
  }
  r.lids = mesh.lids;
  for (Lid& l : r.lids)
    for (int& i : l.ring) i = num.solver_node[i];
  return r;
}

namespace {
void require_all_nodes(std::size_t nodes, const Numbering& num, const char* what) {
  if (nodes != num.user_node.size())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(nodes) + " nodes for a numbering of " +
                                std::to_string(num.user_node.size()));
}
}  // namespace

std::vector<Vec3> to_solver_order(const std::vector<Vec3>& user_positions, const Numbering& num) {
  if (num.identity()) return user_positions;
  require_all_nodes(user_positions.size(), num, "to_solver_order");
  std::vector<Vec3> p(user_positions.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = user_positions[num.user_node[i]];
  return p;
}

std::vector<double> node_data_to_user(const std::vector<double>& solver, int width, const Numbering& num) {
  return num.identity() ? solver : to_user_order(solver, width, num.user_node, "node_data_to_user");
}

std::vector<double> triangle_data_to_user(const std::vector<double>& solver, int width, const Numbering& num) {
  return num.identity() ? solver : to_user_order(solver, width, num.user_triangle, "triangle_data_to_user");
}

std::vector<Vec3> positions_to_user(const std::vector<Vec3>& solver, const Numbering& num) {
  if (num.identity()) return solver;
  require_all_nodes(solver.size(), num, "positions_to_user");
  std::vector<Vec3> u(solver.size());
  for (std::size_t i = 0; i < solver.size(); ++i) u[num.user_node[i]] = solver[i];
  return u;
}

std::vector<std::array<int, 3>> triangles_to_user(const std::vector<std::array<int, 3>>& solver, const Numbering& num) {
  if (num.identity()) return solver;
  std::vector<std::array<int, 3>> u(solver.size());
  for (std::size_t t = 0; t < solver.size(); ++t)
    for (int k = 0; k < 3; ++k) u[num.user_triangle[t]][k] = num.user_node[solver[t][k]];
  return u;
}

double median_index_spread(const Mesh& mesh) {
  if (mesh.triangles.empty()) return 0;
  std::vector<int> s(mesh.triangles.size());
  for (std::size_t t = 0; t < s.size(); ++t) {
    const auto& n = mesh.triangles[t];
    s[t] = std::max({n[0], n[1], n[2]}) - std::min({n[0], n[1], n[2]});
  }
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  return s[s.size() / 2];
}

}  // namespace geometry

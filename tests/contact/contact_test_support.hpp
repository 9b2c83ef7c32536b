#pragma once
// Fixtures of the contact unit tests: flat position arrays, two overlapping sheets, a crumpled
// sheet, a brute-force reference of the active pairs.

#include "contact/contact_model.hpp"
#include "geometry/mesh.hpp"
#include "geometry/shapes.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <random>
#include <vector>

namespace contact_test {

using geometry::Mesh;
using geometry::Vec3;

inline std::vector<double> flat(const std::vector<Vec3>& p) {
  std::vector<double> x(3 * p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int c = 0; c < 3; ++c) x[3 * i + c] = p[i][c];
  return x;
}

// Appends mesh b to mesh a (node indices of b shifted).
inline Mesh merge(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.positions = a.positions;
  m.triangles = a.triangles;
  const int off = a.num_nodes();
  for (const auto& p : b.positions) m.positions.push_back(p);
  for (auto t : b.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return m;
}

// Two n x n sheets of cell size l: the first in z = 0, the second rotated by a random angle
// about z, shifted and lifted to z ~ 0.5 h with random z noise +-0.3 h (both sheets also get
// in-plane noise 0.1 l), so that many point-triangle and edge-edge pairs are active.
inline Mesh two_overlapping_sheets(int n, double l, double h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Mesh a = geometry::make_structured_rectangle(n * l, n * l, n, n);
  Mesh b = a;
  for (auto& p : a.positions) p += Vec3(0.1 * l * u(gen), 0.1 * l * u(gen), 0.3 * h * u(gen));
  const double angle = 0.3 + 0.5 * (u(gen) + 1);
  const Eigen::AngleAxisd rot(angle, Vec3::UnitZ());
  const Vec3 centre(0.5 * n * l, 0.5 * n * l, 0);
  const Vec3 shift = centre - rot * centre + Vec3(0.37 * l, 0.21 * l, 0.5 * h);
  for (auto& p : b.positions)
    p = rot * p + shift + Vec3(0.1 * l * u(gen), 0.1 * l * u(gen), 0.3 * h * u(gen));
  return merge(a, b);
}

// A unit sheet of cells of size l crumpled: Z-folded into 4 layers along x (fold lines every
// 0.25) and 2 layers along y (fold line at 0.5), the 8 layers 0.6 h apart, then shaken by
// +-0.2 l in plane and +-0.4 h out of plane: layers far apart in the mesh graph lie within h*
// of each other everywhere, with every orientation of crossing edges.
inline std::vector<double> crumpled_positions(const Mesh& sheet, double l, double h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto zigzag = [](double s, double w, int& layer) {
    layer = std::min(static_cast<int>(std::floor(s / w)), static_cast<int>(std::lround(1.0 / w)) - 1);
    const double frac = s / w - layer;
    return w * (layer % 2 == 0 ? frac : 1 - frac);
  };
  std::vector<Vec3> p = sheet.positions;
  for (auto& q : p) {
    int lx = 0, ly = 0;
    const double x = zigzag(q.x(), 0.25, lx), y = zigzag(q.y(), 0.5, ly);
    q = Vec3(x + 0.2 * l * u(gen), y + 0.2 * l * u(gen), 0.6 * h * (lx + 4 * ly) + 0.4 * h * u(gen));
  }
  return flat(p);
}

// Edge P (-1,0,0)-(1,0,0) (nodes 0-1) and edge R (cx,-1,d)-(cx,1,d) (nodes 3-4), crossing at
// s = (1 + cx)/2, t = 0.5; each edge in a triangle whose third corner (nodes 2, 5) is 5 m away
// along its own plane.
inline Mesh crossing_edges(double cx, double d) {
  Mesh m;
  m.positions = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, -5), Vec3(cx, -1, d), Vec3(cx, 1, d), Vec3(cx, 0, 5)};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  return m;
}

// Contact parameters without damping: h* [m], k_p [N/m].
inline contact::ContactParams elastic(double h, double k) {
  contact::ContactParams p;
  p.thickness = h;
  p.stiffness = k;
  p.damping_ratio = 0;
  return p;
}

// The active pairs of the last add_forces as sorted (kind, first, second) keys, to compare broad
// phases and Verlet-list states.
using PairKey = std::tuple<int, int, int>;
inline std::vector<PairKey> sorted_pairs(const contact::ContactModel& m) {
  std::vector<PairKey> out;
  for (const auto& a : m.active_pairs()) out.emplace_back(static_cast<int>(a.kind), a.first, a.second);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace contact_test

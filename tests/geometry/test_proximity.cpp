// Proximity queries (geometry/proximity.hpp): exact self-intersection and closest non-adjacent
// triangle pairs, against hand-built configurations, closed reference meshes, a tube pushed
// through itself (cross-checked by brute force), and a timing run at 10^4 / 10^5 triangles.
#include "geometry/components.hpp"
#include "geometry/proximity.hpp"
#include "geometry/shapes.hpp"
#include "geometry_test_utils.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

using geometry::Mesh;
using geometry::Vec3;

namespace {

const double* xs(const Mesh& m) { return m.positions[0].data(); }

Mesh two_triangles(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  Mesh m;
  for (const auto& p : a) m.positions.push_back(p);
  for (const auto& p : b) m.positions.push_back(p);
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  return m;
}

// Independent double-precision test (for generic positions): does segment pq cross triangle abc?
bool segment_hits_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  const double s1 = n.dot((b - a).cross(x - a)), s2 = n.dot((c - b).cross(x - b)),
               s3 = n.dot((a - c).cross(x - c));
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool triangles_cross(const Mesh& m, int s, int t) {
  const auto& A = m.triangles[s];
  const auto& B = m.triangles[t];
  const auto& x = m.positions;
  for (int k = 0; k < 3; ++k) {
    if (segment_hits_triangle(x[A[k]], x[A[(k + 1) % 3]], x[B[0]], x[B[1]], x[B[2]])) return true;
    if (segment_hits_triangle(x[B[k]], x[B[(k + 1) % 3]], x[A[0]], x[A[1]], x[A[2]])) return true;
  }
  return false;
}

bool adjacent(const Mesh& m, int s, int t) {
  for (int a : m.triangles[s])
    for (int b : m.triangles[t])
      if (a == b) return true;
  return false;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_proximity)

BOOST_AUTO_TEST_CASE(parallel_triangles_exact_distance) {
  for (double d : {1.0, 1e-3, 0.37}) {
    const Mesh m = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                 {Vec3(0.1, 0.1, d), Vec3(0.6, 0.1, d), Vec3(0.1, 0.6, d)});
    BOOST_TEST(geometry::intersecting_triangle_pairs(m, xs(m)).empty());
    const auto c = geometry::closest_nonadjacent_pair(m, xs(m), 2.0 * d);
    BOOST_TEST(std::abs(c.distance - d) <= 1e-15 * std::max(1.0, d));
    BOOST_TEST(c.first == 0);
    BOOST_TEST(c.second == 1);
    BOOST_TEST(c.degenerate_triangles == 0);
    BOOST_TEST(std::abs(geometry::min_nonadjacent_distance(m, xs(m), 1.0001 * d) - d) <= 1e-15);
    // beyond the search radius: +infinity, no pair
    const auto none = geometry::closest_nonadjacent_pair(m, xs(m), 0.5 * d);
    BOOST_TEST(std::isinf(none.distance));
    BOOST_TEST(none.first == -1);
  }
  // offset sideways: closest points are edge-edge, distance sqrt(d^2 + gap^2)
  const Mesh m = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                               {Vec3(-0.5, 1.0 + 0.3, 0.4), Vec3(1.0, 1.3, 0.4), Vec3(0.5, 2.0, 0.4)});
  // nearest point of the lower triangle to the upper one's edge y = 1.3 is (0, 1, 0)
  BOOST_TEST(std::abs(geometry::min_nonadjacent_distance(m, xs(m), 1.0) - std::hypot(0.3, 0.4)) < 1e-15);
}

BOOST_AUTO_TEST_CASE(crossing_and_touching_pairs) {
  // crossing: a vertical triangle through the middle of a horizontal one
  const Mesh cross = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                   {Vec3(0.2, 0.2, -0.5), Vec3(0.3, 0.3, 0.5), Vec3(0.2, 0.25, 0.5)});
  BOOST_TEST((geometry::intersecting_triangle_pairs(cross, xs(cross)) ==
              std::vector<std::pair<int, int>>{{0, 1}}));
  BOOST_TEST(geometry::min_nonadjacent_distance(cross, xs(cross), 0.1) == 0.0);
  // touching at a vertex (coincident positions, distinct nodes)
  const Mesh vertex = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                    {Vec3(1, 0, 0), Vec3(2, 0, 1), Vec3(2, 1, 0)});
  BOOST_TEST(geometry::intersecting_triangle_pairs(vertex, xs(vertex)).size() == 1u);
  BOOST_TEST(geometry::min_nonadjacent_distance(vertex, xs(vertex), 0.1) == 0.0);
  // a vertex exactly on the other's interior (exact binary fractions)
  const Mesh on_face = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                     {Vec3(0.25, 0.25, 0), Vec3(0.5, 0.25, 1), Vec3(0.25, 0.5, 1)});
  BOOST_TEST(geometry::intersecting_triangle_pairs(on_face, xs(on_face)).size() == 1u);
  // ... and the same lifted by the smallest step: no longer touching
  Mesh lifted = on_face;
  lifted.positions[3].z() = std::nextafter(0.0, 1.0);
  BOOST_TEST(geometry::intersecting_triangle_pairs(lifted, xs(lifted)).empty());
  // (the distance itself is computed in double precision: a 5e-324 gap squares to 0)
  lifted.positions[3].z() = 1e-9;
  BOOST_TEST(std::abs(geometry::min_nonadjacent_distance(lifted, xs(lifted), 0.1) - 1e-9) < 1e-24);
  // coplanar overlap
  const Mesh coplanar = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                      {Vec3(0.2, 0.2, 0), Vec3(1.2, 0.2, 0), Vec3(0.2, 1.2, 0)});
  BOOST_TEST(geometry::intersecting_triangle_pairs(coplanar, xs(coplanar)).size() == 1u);
  // adjacent triangles (a shared node) are never reported, even if they overlap
  Mesh folded;
  folded.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.9, 0.2, 0)};
  folded.triangles = {{0, 1, 2}, {0, 3, 2}};
  BOOST_TEST(geometry::intersecting_triangle_pairs(folded, xs(folded)).empty());
  BOOST_TEST(std::isinf(geometry::min_nonadjacent_distance(folded, xs(folded), 10.0)));
}

BOOST_AUTO_TEST_CASE(degenerate_triangles_are_tested_as_segments_and_points) {
  // a collinear "triangle" (a segment from z = -1 to z = 1) piercing a regular one
  Mesh m = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                         {Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0.5)});
  auto r = geometry::find_self_intersections(m, xs(m));
  BOOST_TEST(r.degenerate_triangles == 1);
  BOOST_TEST(r.pairs.size() == 1u);
  // the segment moved off the triangle: distance to its edge x = 0 ... exactly 0.2 away in x
  for (int v : {3, 4, 5}) m.positions[v].x() = -0.2;
  r = geometry::find_self_intersections(m, xs(m));
  BOOST_TEST(r.pairs.empty());
  BOOST_TEST(std::abs(geometry::min_nonadjacent_distance(m, xs(m), 1.0) - 0.2) < 1e-15);
  // a triangle collapsed to a point above the other
  for (int v : {3, 4, 5}) m.positions[v] = Vec3(0.25, 0.25, 0.5);
  const auto c = geometry::closest_nonadjacent_pair(m, xs(m), 1.0);
  BOOST_TEST(c.degenerate_triangles == 1);
  BOOST_TEST(std::abs(c.distance - 0.5) < 1e-15);
  m.positions[3].z() = m.positions[4].z() = m.positions[5].z() = 0.0;
  BOOST_TEST(geometry::intersecting_triangle_pairs(m, xs(m)).size() == 1u);
}

BOOST_AUTO_TEST_CASE(closed_meshes_do_not_self_intersect) {
  const Mesh sphere = geometry::make_sphere(1.0, 0.1);
  const Mesh tube = geometry::make_tube(0.06, 0.5, 0.01, 4, true);
  const Mesh torus = geometry::make_torus(1.8, 0.3, 0.1, 3);
  for (const Mesh* m : {&sphere, &tube, &torus}) {
    const auto r = geometry::find_self_intersections(*m, xs(*m), 0);
    BOOST_TEST(r.pairs.empty());
    BOOST_TEST(r.degenerate_triangles == 0);
    BOOST_TEST(r.candidate_pairs > 0u);  // touching boxes of non-adjacent neighbours were tested
    const double h = geometry::mean_edge_length(*m);
    const auto c = geometry::closest_nonadjacent_pair(*m, xs(*m), 2.0 * h);
    BOOST_TEST_MESSAGE("closest non-adjacent pair: " << c.distance << " (mean edge " << h << "), "
                                                      << c.candidate_pairs << " candidates");
    BOOST_TEST(c.distance > 0.0);
    BOOST_TEST(c.distance < 2.0 * h);
    BOOST_TEST(!adjacent(*m, c.first, c.second));
    // same answer with a search radius covering much more
    const auto wide = geometry::closest_nonadjacent_pair(*m, xs(*m), 6.0 * h);
    BOOST_TEST(wide.distance == c.distance);
    BOOST_TEST(wide.first == c.first);
    BOOST_TEST(wide.second == c.second);
  }
}

BOOST_AUTO_TEST_CASE(tube_pushed_through_itself) {
  // closed tube: the upper half (y > 0) pushed down by 1.5 r, through the lower half
  const double r = 0.06;
  Mesh m = geometry::make_tube(r, 0.4, 0.01, 2, true);
  for (auto& p : m.positions)
    if (p.y() > 1e-12) p.y() -= 1.5 * r;
  const auto all = geometry::find_self_intersections(m, xs(m), 0);
  BOOST_TEST_MESSAGE("pushed closed tube: " << all.pairs.size() << " intersecting pairs of "
                                            << m.num_triangles() << " triangles");
  BOOST_TEST(all.pairs.size() > 100u);
  BOOST_TEST(!all.truncated);
  const auto first = geometry::find_self_intersections(m, xs(m), 10);
  BOOST_TEST(first.truncated);
  BOOST_TEST(first.pairs.size() == 10u);
  for (const auto& p : first.pairs)
    BOOST_TEST(std::binary_search(all.pairs.begin(), all.pairs.end(), p));
  BOOST_TEST(geometry::intersecting_triangle_pairs(m, xs(m)).size() == 100u);  // default limit
  BOOST_TEST(geometry::min_nonadjacent_distance(m, xs(m), 1e-3) == 0.0);

  // open structured tube, generic positions: exact pairs == brute-force double-precision check
  Mesh open = geometry::make_open_tube_structured(r, 0.3, 16, 20);
  for (auto& p : open.positions)
    if (p.y() > 1e-12) {
      p.y() -= 1.5 * r;
      p.z() += 0.013 * p.x() + 0.007;
    }
  std::set<std::pair<int, int>> brute;
  for (int s = 0; s < open.num_triangles(); ++s)
    for (int t = s + 1; t < open.num_triangles(); ++t)
      if (!adjacent(open, s, t) && triangles_cross(open, s, t)) brute.insert({s, t});
  const auto found = geometry::intersecting_triangle_pairs(open, xs(open), 0);
  BOOST_TEST_MESSAGE("pushed open tube: " << found.size() << " pairs, brute force " << brute.size());
  BOOST_TEST(!brute.empty());
  BOOST_TEST((std::set<std::pair<int, int>>(found.begin(), found.end()) == brute));
}

// The monitor of every step gives the answers of find_self_intersections at every state of a
// motion that pushes a closed tube's upper half down through its lower half and back, in steps
// of 0.01 r and with a jump of 0.3 r (beyond its margin), rebuilding its list rarely.
BOOST_AUTO_TEST_CASE(intersection_monitor_equals_the_full_test_along_a_motion) {
  const double r = 0.06;
  const Mesh m = geometry::make_tube(r, 0.3, 0.015, 2, true);
  std::vector<double> x0(3 * m.num_nodes());
  for (int i = 0; i < m.num_nodes(); ++i)
    for (int k = 0; k < 3; ++k) x0[3 * i + k] = m.positions[i][k];
  geometry::IntersectionMonitor monitor(m, 0.1 * r);
  int states_with = 0, calls = 0;
  for (int s = 0; s <= 300; ++s) {
    const double down = (s <= 150 ? s : 300 - s) * 0.01 * r + (s == 200 ? 0.3 * r : 0.0);
    std::vector<double> x = x0;
    for (int i = 0; i < m.num_nodes(); ++i)
      if (x0[3 * i + 1] > 1e-12) x[3 * i + 1] -= down, x[3 * i + 2] += 0.05 * down;
    const auto full = geometry::find_self_intersections(m, x.data(), 0);
    const auto mon = monitor.check(x.data(), 0);
    ++calls;
    std::vector<std::pair<int, int>> got = mon.pairs;
    std::sort(got.begin(), got.end());
    BOOST_TEST_CONTEXT("state " << s << ", down " << down / r << " r") { BOOST_TEST((got == full.pairs)); }
    states_with += !full.pairs.empty();
  }
  BOOST_TEST_MESSAGE("monitor: " << states_with << " of " << calls << " states intersect; " << monitor.rebuilds()
                                 << " rebuilds, " << monitor.stored_pairs() << " stored pairs");
  BOOST_TEST(states_with > 100);
  BOOST_TEST(states_with < calls);
  BOOST_TEST(monitor.rebuilds() < calls / 3);
  BOOST_CHECK_THROW(geometry::IntersectionMonitor(m, 0.0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(timing_10k_and_100k_triangles) {
  for (const auto& [n_major, n_minor] : {std::pair{100, 50}, std::pair{250, 200}}) {
    const Mesh m = geometry::make_torus_structured(1.0, 0.3, n_major, n_minor);
    auto t0 = std::chrono::steady_clock::now();
    const auto r = geometry::find_self_intersections(m, xs(m), 0);
    const double t_int = seconds_since(t0);
    BOOST_TEST(r.pairs.empty());
    const double h = geometry::mean_edge_length(m);
    t0 = std::chrono::steady_clock::now();
    const auto c = geometry::closest_nonadjacent_pair(m, xs(m), h);
    const double t_dist = seconds_since(t0);
    BOOST_TEST(c.distance > 0.0);
    BOOST_TEST(c.distance < h);
    // the same torus squashed through itself (z -> -z for the upper half shifted down)
    Mesh squashed = m;
    for (auto& p : squashed.positions)
      if (p.z() > 0.0) p.z() -= 0.45;
    t0 = std::chrono::steady_clock::now();
    const auto rs = geometry::find_self_intersections(squashed, xs(squashed), 0);
    const double t_squashed = seconds_since(t0);
    BOOST_TEST(!rs.pairs.empty());
    BOOST_TEST_MESSAGE(m.num_triangles() << " triangles: self-intersection " << t_int << " s ("
                                         << r.candidate_pairs << " candidate pairs), closest pair "
                                         << t_dist << " s (" << c.candidate_pairs
                                         << " candidates), squashed: " << rs.pairs.size()
                                         << " pairs in " << t_squashed << " s");
  }
}

BOOST_AUTO_TEST_CASE(rejects_bad_input) {
  Mesh m = two_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                         {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)});
  BOOST_CHECK_THROW(geometry::intersecting_triangle_pairs(m, nullptr), std::invalid_argument);
  BOOST_CHECK_THROW(geometry::min_nonadjacent_distance(m, xs(m), -1.0), std::invalid_argument);
  BOOST_CHECK_THROW(geometry::min_nonadjacent_distance(m, xs(m), INFINITY), std::invalid_argument);
  m.triangles[1][2] = 6;
  BOOST_CHECK_THROW(geometry::intersecting_triangle_pairs(m, xs(m)), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()

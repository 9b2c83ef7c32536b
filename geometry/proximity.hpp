#pragma once
// Proximity queries between the triangles of a (deformed) surface mesh: exact self-intersection
// and smallest distance between non-adjacent triangles, e.g. to check that a folded state does
// not penetrate itself and how close its layers come (self-contact, papers/physics.md section 2).
//
// Positions are given separately from the mesh (x: #nodes*3 coordinates [m], node i at x[3i],
// x[3i+1], x[3i+2]; for the reference state pass mesh.positions[0].data()); only
// mesh.triangles is used. Two triangles are adjacent if they share a node; adjacent pairs are
// never tested (they touch by construction). Broad phase: CGAL::box_self_intersection_d over the
// triangles' bounding boxes (closed boxes, so touching boxes count), narrow phase with the CGAL
// Exact_predicates_inexact_constructions_kernel.
// Degenerate (zero-area: collinear or coincident corners, decided exactly) triangles are not
// an error: they are tested as the segment (between their two farthest corners) or the point they
// collapse to, so the answers stay exact; their number is reported (ProximityStats).
// Throws std::invalid_argument if x is null or a triangle refers to a node outside
// [0, num_nodes()), or if search_radius is negative or not finite.

#include "geometry/mesh.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace geometry {

struct IntersectionReport {
  // Intersecting non-adjacent pairs (first < second), sorted; at most max_pairs of them.
  std::vector<std::pair<int, int>> pairs;
  bool truncated = false;           // the search stopped after max_pairs pairs
  std::size_t candidate_pairs = 0;  // non-adjacent pairs whose boxes overlap (narrow-phase tests)
  int degenerate_triangles = 0;     // zero-area triangles (tested as segments / points)
};

// Exact triangle-triangle intersection (CGAL::do_intersect on Triangle_3, exact predicates) of
// every pair of triangles sharing no node; touching (a common point, e.g. a vertex of one on the
// other) counts as intersecting. Stops after max_pairs pairs (max_pairs = 0: no limit); which
// pairs are returned when the search stops early is deterministic but not specified.
IntersectionReport find_self_intersections(const Mesh& mesh, const double* x,
                                           std::size_t max_pairs = 100);
// Same, only the pairs.
std::vector<std::pair<int, int>> intersecting_triangle_pairs(const Mesh& mesh, const double* x,
                                                             std::size_t max_pairs = 100);

// The exact test of find_self_intersections on every step of a run, at a fraction of its cost:
// a list of the non-adjacent pairs whose boxes, inflated by margin / 2 on every side, overlap at
// the positions X of the list's last rebuild (CGAL::box_self_intersection_d), rebuilt once some
// node has moved more than margin / 2 along some axis since X. Complete: a triangle's box at x
// lies within its box at X inflated by D = max_i |x_i - X_i|_inf, so a pair whose boxes overlap
// at x overlapped at X inflated by D <= margin / 2 and is in the list; a pair whose boxes do not
// overlap at x cannot intersect. Of the listed pairs those with overlapping boxes at x are tested
// by CGAL::do_intersect (exact predicates). The same answers as find_self_intersections (up to
// which pairs are kept beyond max_pairs); independent of the contact model's own lists.
class IntersectionMonitor {
 public:
  IntersectionMonitor(const Mesh& mesh, double margin);  // margin [m] > 0
  IntersectionReport check(const double* x, std::size_t max_pairs = 100);
  long rebuilds() const { return rebuilds_; }
  std::size_t stored_pairs() const { return pairs_.size(); }

 private:
  const Mesh& mesh_;
  double margin_;
  std::vector<double> x_rebuild_;
  std::vector<std::pair<int, int>> pairs_;
  long rebuilds_ = 0;
};

struct ClosestPair {
  double distance;  // [m]; +infinity if no non-adjacent pair lies within the search radius
  int first = -1;   // triangle indices, first < second (-1 if none)
  int second = -1;
  std::size_t candidate_pairs = 0;  // non-adjacent pairs whose inflated boxes overlap
  int degenerate_triangles = 0;
};

// Smallest distance between two triangles sharing no node (0 if two of them intersect), over the
// pairs whose bounding boxes, inflated by search_radius / 2 on every side, overlap: every pair
// closer than search_radius is considered, farther pairs may or may not be. Triangle-triangle
// distance: CGAL::squared_distance(Triangle_3, Triangle_3) (the minimum over the point-triangle
// and segment-segment distances), computed in double precision. Ties: the lexicographically
// smallest (first, second) pair.
ClosestPair closest_nonadjacent_pair(const Mesh& mesh, const double* x, double search_radius);
// Same, the distance only [m] (+infinity if no pair is within search_radius).
double min_nonadjacent_distance(const Mesh& mesh, const double* x, double search_radius);

}  // namespace geometry

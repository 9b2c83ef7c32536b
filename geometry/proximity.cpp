#include "geometry/proximity.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>

namespace geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;
// A triangle, or what a degenerate one collapses to.
using Primitive = std::variant<Point, Segment, Triangle>;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;

struct Prepared {
  std::vector<Primitive> primitive;  // per triangle
  std::vector<CGAL::Bbox_3> bbox;    // per triangle
  int degenerate = 0;
};

Prepared prepare(const Mesh& mesh, const double* x, const char* function) {
  if (x == nullptr && mesh.num_triangles() > 0)
    throw std::invalid_argument(std::string(function) + ": x is null");
  Prepared out;
  out.primitive.reserve(mesh.triangles.size());
  out.bbox.reserve(mesh.triangles.size());
  const int n = mesh.num_nodes();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    Point p[3];
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (v < 0 || v >= n)
        throw std::invalid_argument(std::string(function) + ": triangle " + std::to_string(t) +
                                    " refers to node " + std::to_string(v) + " of " +
                                    std::to_string(n));
      const double* q = x + 3 * static_cast<std::size_t>(v);
      if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2])))
        throw std::invalid_argument(std::string(function) + ": x of node " + std::to_string(v) +
                                    " is not finite");
      p[k] = Point(q[0], q[1], q[2]);
    }
    out.bbox.push_back(p[0].bbox() + p[1].bbox() + p[2].bbox());
    if (!CGAL::collinear(p[0], p[1], p[2])) {
      out.primitive.emplace_back(Triangle(p[0], p[1], p[2]));
      continue;
    }
    ++out.degenerate;
    if (p[0] == p[1] && p[1] == p[2]) {
      out.primitive.emplace_back(p[0]);
      continue;
    }
    // collinear: the segment between the two farthest corners covers the third
    int a = 0, b = 1;
    double best = CGAL::squared_distance(p[0], p[1]);
    for (auto [i, j] : {std::pair{1, 2}, std::pair{0, 2}}) {
      const double d = CGAL::squared_distance(p[i], p[j]);
      if (d > best) best = d, a = i, b = j;
    }
    out.primitive.emplace_back(Segment(p[a], p[b]));
  }
  return out;
}

bool share_node(const std::array<int, 3>& s, const std::array<int, 3>& t) {
  for (int a : s)
    for (int b : t)
      if (a == b) return true;
  return false;
}

bool intersect(const Primitive& a, const Primitive& b) {
  return std::visit([](const auto& u, const auto& v) { return CGAL::do_intersect(u, v); }, a, b);
}

// squared distances between primitives (CGAL 5.5 has no Segment_3 - Triangle_3 distance)
double sq(const Point& a, const Point& b) { return CGAL::squared_distance(a, b); }
double sq(const Point& a, const Segment& b) { return CGAL::squared_distance(a, b); }
double sq(const Point& a, const Triangle& b) { return CGAL::squared_distance(a, b); }
double sq(const Segment& a, const Segment& b) { return CGAL::squared_distance(a, b); }
double sq(const Segment& a, const Triangle& b) {
  if (CGAL::do_intersect(a, b)) return 0.0;
  double d = std::min(CGAL::squared_distance(a.source(), b), CGAL::squared_distance(a.target(), b));
  for (int k = 0; k < 3; ++k)
    d = std::min(d, CGAL::squared_distance(a, Segment(b.vertex(k), b.vertex(k + 1))));
  return d;
}
// Two disjoint triangles: their distance is attained between a vertex of one and the other
// triangle, or between two edges (6 point-triangle + 9 segment-segment distances). CGAL 5.5's
// squared_distance(Triangle_3, Triangle_3) returned 0 for two disjoint coplanar cap triangles
// 1.7 mm apart (found by case fold_no_intersection at --full), so it is not used.
double sq(const Triangle& a, const Triangle& b) {
  if (CGAL::do_intersect(a, b)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    d = std::min(d, CGAL::squared_distance(a.vertex(k), b));
    d = std::min(d, CGAL::squared_distance(b.vertex(k), a));
    const Segment ea(a.vertex(k), a.vertex(k + 1));
    for (int m = 0; m < 3; ++m) d = std::min(d, CGAL::squared_distance(ea, Segment(b.vertex(m), b.vertex(m + 1))));
  }
  return d;
}
template <class A, class B>
double sq(const A& a, const B& b) {  // the remaining orders
  return sq(b, a);
}

double squared_distance(const Primitive& a, const Primitive& b) {
  return std::visit([](const auto& u, const auto& v) { return sq(u, v); }, a, b);
}

std::vector<Box> make_boxes(const Prepared& p, double inflate) {
  std::vector<Box> boxes;
  boxes.reserve(p.bbox.size());
  for (std::size_t t = 0; t < p.bbox.size(); ++t) {
    const CGAL::Bbox_3& b = p.bbox[t];
    double lo[3] = {b.xmin() - inflate, b.ymin() - inflate, b.zmin() - inflate};
    double hi[3] = {b.xmax() + inflate, b.ymax() + inflate, b.zmax() + inflate};
    boxes.emplace_back(lo, hi, static_cast<int>(t));
  }
  return boxes;
}

struct StopSearch {};

}  // namespace

IntersectionReport find_self_intersections(const Mesh& mesh, const double* x, std::size_t max_pairs) {
  const Prepared p = prepare(mesh, x, "find_self_intersections");
  IntersectionReport report;
  report.degenerate_triangles = p.degenerate;
  std::vector<Box> boxes = make_boxes(p, 0.0);
  auto callback = [&](const Box& a, const Box& b) {
    const int s = a.info(), t = b.info();
    if (share_node(mesh.triangles[s], mesh.triangles[t])) return;
    ++report.candidate_pairs;
    if (!intersect(p.primitive[s], p.primitive[t])) return;
    report.pairs.emplace_back(std::min(s, t), std::max(s, t));
    if (max_pairs > 0 && report.pairs.size() >= max_pairs) {
      report.truncated = true;
      throw StopSearch{};
    }
  };
  try {
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), callback);
  } catch (const StopSearch&) {
  }
  std::sort(report.pairs.begin(), report.pairs.end());
  return report;
}

std::vector<std::pair<int, int>> intersecting_triangle_pairs(const Mesh& mesh, const double* x,
                                                             std::size_t max_pairs) {
  return find_self_intersections(mesh, x, max_pairs).pairs;
}

IntersectionMonitor::IntersectionMonitor(const Mesh& mesh, double margin) : mesh_(mesh), margin_(margin) {
  if (!(std::isfinite(margin) && margin > 0))
    throw std::invalid_argument("IntersectionMonitor: margin must be finite and > 0 (got " + std::to_string(margin) + ")");
}

IntersectionReport IntersectionMonitor::check(const double* x, std::size_t max_pairs) {
  const Prepared p = prepare(mesh_, x, "IntersectionMonitor::check");
  const std::size_t n3 = 3 * static_cast<std::size_t>(mesh_.num_nodes());
  double moved = std::numeric_limits<double>::infinity();
  if (x_rebuild_.size() == n3) {
    moved = 0;
    for (std::size_t i = 0; i < n3; ++i) moved = std::max(moved, std::abs(x[i] - x_rebuild_[i]));
  }
  if (!(moved <= 0.5 * margin_)) {  // rebuild at x: the pairs whose boxes inflated by margin / 2 overlap
    pairs_.clear();
    std::vector<Box> boxes = make_boxes(p, 0.5 * margin_);
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
      const int s = std::min(a.info(), b.info()), t = std::max(a.info(), b.info());
      if (!share_node(mesh_.triangles[s], mesh_.triangles[t])) pairs_.emplace_back(s, t);
    });
    std::sort(pairs_.begin(), pairs_.end());
    x_rebuild_.assign(x, x + n3);
    ++rebuilds_;
  }
  IntersectionReport report;
  report.degenerate_triangles = p.degenerate;
  for (const auto& [s, t] : pairs_) {
    if (!CGAL::do_overlap(p.bbox[s], p.bbox[t])) continue;
    ++report.candidate_pairs;
    if (!intersect(p.primitive[s], p.primitive[t])) continue;
    report.pairs.emplace_back(s, t);
    if (max_pairs > 0 && report.pairs.size() >= max_pairs) {
      report.truncated = true;
      break;
    }
  }
  return report;
}

ClosestPair closest_nonadjacent_pair(const Mesh& mesh, const double* x, double search_radius) {
  if (!(std::isfinite(search_radius) && search_radius >= 0.0))
    throw std::invalid_argument("closest_nonadjacent_pair: search_radius must be finite and >= 0 (got " +
                                std::to_string(search_radius) + ")");
  const Prepared p = prepare(mesh, x, "closest_nonadjacent_pair");
  ClosestPair best;
  best.distance = std::numeric_limits<double>::infinity();
  best.degenerate_triangles = p.degenerate;
  // half the radius on each box (with a little margin against rounding of the inflated bounds)
  std::vector<Box> boxes = make_boxes(p, 0.5 * search_radius * (1.0 + 1e-12));
  double best_sq = std::numeric_limits<double>::infinity();
  const double radius_sq = search_radius * search_radius;
  auto callback = [&](const Box& a, const Box& b) {
    const int s = std::min(a.info(), b.info()), t = std::max(a.info(), b.info());
    if (share_node(mesh.triangles[s], mesh.triangles[t])) return;
    ++best.candidate_pairs;
    const double d = squared_distance(p.primitive[s], p.primitive[t]);
    if (d > radius_sq) return;
    if (d < best_sq || (d == best_sq && std::pair(s, t) < std::pair(best.first, best.second))) {
      best_sq = d;
      best.first = s;
      best.second = t;
    }
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), callback);
  if (best.first >= 0) best.distance = std::sqrt(best_sq);
  return best;
}

double min_nonadjacent_distance(const Mesh& mesh, const double* x, double search_radius) {
  return closest_nonadjacent_pair(mesh, x, search_radius).distance;
}

}  // namespace geometry

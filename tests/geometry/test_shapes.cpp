// gmsh shapes and the structured rectangle: topology, groups, orientation, exactness of special
// nodes, and second-order convergence of areas and volumes with the target edge length h.
#include "geometry/shapes.hpp"
#include "geometry_test_utils.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <tuple>
#include <set>
#include <stdexcept>
#include <string>

using geometry::Mesh;
using geometry::Vec3;
namespace tt = boost::test_tools;

namespace {

bool names(const std::exception& e, const std::string& word) {
  return std::string(e.what()).find(word) != std::string::npos;
}

// For three meshes at h, h/2, h/4: relative errors, and the ratios e(h)/e(h/2) must be ~4
// (second order). The range [3, 5.5] allows for gmsh rounding the number of edges on curves.
template <class Measure>
void check_second_order(const char* what, const std::vector<double>& hs, double exact,
                        double length_scale, Measure measure) {
  std::vector<double> err;
  for (double h : hs) {
    const double e = std::abs(measure(h) - exact) / exact;
    BOOST_TEST_MESSAGE(what << ": h = " << h << "  relative error = " << e);
    // tolerance from the discretisation: a chord of length h misses ~ (h/R)^2/6 of the arc
    BOOST_TEST(e < 2.0 * (h / length_scale) * (h / length_scale), what << " at h=" << h);
    BOOST_TEST(e > 0.0);
    err.push_back(e);
  }
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    const double ratio = err[i] / err[i + 1];
    BOOST_TEST_MESSAGE(what << ": error ratio h=" << hs[i] << " -> " << hs[i + 1] << " : " << ratio);
    BOOST_TEST(ratio > 3.0, what << " ratio " << ratio);
    BOOST_TEST(ratio < 5.5, what << " ratio " << ratio);
  }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_shapes)

// ------------------------------------------------------------------------------------- disc
BOOST_AUTO_TEST_CASE(disc_structure) {
  for (const auto& [R, h] : {std::pair{1.0, 0.1}, std::pair{0.012, 0.0015}}) {
    BOOST_TEST_CONTEXT("R=" << R << " h=" << h) {
      const Mesh m = geometry::make_disc(R, h);
      BOOST_TEST_MESSAGE("disc R=" << R << " h=" << h << ": " << m.num_nodes() << " nodes, "
                                   << m.num_triangles() << " triangles");
      BOOST_TEST(geometry_test::all_nodes_used(m));
      BOOST_TEST(geometry_test::euler_characteristic(m) == 1);

      // flat, +z normals, no degenerate triangle
      for (const auto& x : m.positions) BOOST_TEST(std::abs(x.z()) <= 1e-14 * R);
      int bad = 0;
      for (int t = 0; t < m.num_triangles(); ++t) {
        const Vec3 n = geometry_test::normal(m, t);
        if (!(n.z() > 0.0 && n.z() > 0.999999 * n.norm() && n.norm() > 0.05 * h * h)) ++bad;
      }
      BOOST_TEST(bad == 0);
      // conforming interior: each directed edge once; an undirected edge has 1 (rim) or 2 triangles
      for (const auto& [e, c] : geometry_test::directed_edge_counts(m)) BOOST_TEST(c == 1);

      // centre: exactly one node, exactly at the origin
      const auto& centre = geometry::node_group(m, "centre");
      BOOST_REQUIRE(centre.size() == 1u);
      const Vec3& c = m.positions[centre[0]];
      BOOST_TEST(c.x() == 0.0);
      BOOST_TEST(c.y() == 0.0);
      BOOST_TEST(c.z() == 0.0);

      // rim: on the circle; exactly the boundary of the mesh; a closed head-to-tail loop
      const auto& rim = geometry::node_group(m, "rim");
      BOOST_TEST(geometry_test::is_sorted_unique(rim));
      for (int v : rim) BOOST_TEST(std::abs(m.positions[v].norm() - R) <= 1e-12 * R);
      const std::set<int> rim_set(rim.begin(), rim.end());
      for (int v = 0; v < m.num_nodes(); ++v)
        if (!rim_set.count(v)) BOOST_TEST(m.positions[v].norm() < R * (1.0 - 1e-3));
      BOOST_REQUIRE(m.boundary_curves.count("rim"));
      const auto& curve = m.boundary_curves.at("rim");
      BOOST_TEST(curve.size() == rim.size());
      auto sorted_curve = curve;
      std::sort(sorted_curve.begin(), sorted_curve.end());
      BOOST_TEST((sorted_curve == geometry::boundary_edges(m)));
      for (std::size_t k = 0; k < curve.size(); ++k) {
        BOOST_TEST(curve[k][1] == curve[(k + 1) % curve.size()][0]);
        // counter-clockwise seen from +z
        BOOST_TEST(m.positions[curve[k][0]].cross(m.positions[curve[k][1]]).z() > 0.0);
      }
      BOOST_TEST((geometry::edge_nodes(curve) == rim));
      // about 2 pi R / h rim edges
      const double expected_rim_edges = 2.0 * M_PI * R / h;
      BOOST_TEST(std::abs(curve.size() - expected_rim_edges) <= 0.15 * expected_rim_edges);

      // element group: all triangles
      BOOST_REQUIRE(m.element_groups.count("membrane"));
      BOOST_TEST(m.element_groups.at("membrane").size() == static_cast<std::size_t>(m.num_triangles()));
      BOOST_TEST(geometry_test::is_sorted_unique(m.element_groups.at("membrane")));

      // mean edge length within 20% of the target; no tiny edges
      BOOST_TEST(std::abs(geometry::mean_edge_length(m) / h - 1.0) < 0.2);
      BOOST_TEST(geometry::min_edge_length(m) > 0.3 * h);
    }
  }
}

BOOST_AUTO_TEST_CASE(disc_area_converges_second_order) {
  const double R = 1.0;
  check_second_order("disc area", {0.2, 0.1, 0.05}, M_PI * R * R, R,
                     [&](double h) { return geometry::total_area(geometry::make_disc(R, h)); });
  // the same in millimetres-sized SI units
  const double r = 0.012;
  check_second_order("disc area (R=12 mm)", {0.2 * r, 0.1 * r, 0.05 * r}, M_PI * r * r, r,
                     [&](double h) { return geometry::total_area(geometry::make_disc(r, h)); });
}

BOOST_AUTO_TEST_CASE(disc_invalid_arguments) {
  auto check = [](double R, double h, const char* word) {
    BOOST_CHECK_EXCEPTION(geometry::make_disc(R, h), std::invalid_argument,
                          [&](const std::invalid_argument& e) { return names(e, word); });
  };
  check(0.0, 0.1, "radius");
  check(-1.0, 0.1, "radius");
  check(std::nan(""), 0.1, "radius");
  check(1.0, 0.0, "edge_length");
  check(1.0, -0.1, "edge_length");
  check(1.0, 1.5, "edge_length");
  check(1.0, INFINITY, "edge_length");
}

BOOST_AUTO_TEST_CASE(gmsh_sessions_are_independent) {
  // repeated calls start from a clean gmsh state: identical meshes
  const Mesh a = geometry::make_disc(1.0, 0.2);
  const Mesh b = geometry::make_disc(1.0, 0.2);
  BOOST_TEST(a.num_nodes() == b.num_nodes());
  BOOST_TEST((a.triangles == b.triangles));
  BOOST_TEST((a.positions == b.positions));
}

// ------------------------------------------------------------------------- capped cylinder
BOOST_AUTO_TEST_CASE(cylinder_structure) {
  for (const auto& [R, L, h] : {std::tuple{0.012, 0.2, 0.004}, std::tuple{1.0, 2.0, 0.2}}) {
    BOOST_TEST_CONTEXT("R=" << R << " L=" << L << " h=" << h) {
      const Mesh m = geometry::make_capped_cylinder(R, L, h);
      BOOST_TEST_MESSAGE("cylinder R=" << R << " L=" << L << " h=" << h << ": " << m.num_nodes()
                                       << " nodes, " << m.num_triangles() << " triangles");
      std::string why;
      BOOST_TEST(geometry_test::is_closed_and_consistent(m, &why), why);
      BOOST_TEST(geometry_test::euler_characteristic(m) == 2);
      BOOST_TEST(geometry_test::all_nodes_used(m));
      BOOST_TEST(geometry::enclosed_volume(m) > 0.0);
      BOOST_TEST(geometry::boundary_edges(m).empty());
      BOOST_TEST(m.boundary_curves.empty());
      // no duplicate nodes along the seam or the cap rims
      std::set<std::array<long long, 3>> keys;
      for (const auto& x : m.positions)
        keys.insert({std::llround(x.x() / (1e-6 * h)), std::llround(x.y() / (1e-6 * h)),
                     std::llround(x.z() / (1e-6 * h))});
      BOOST_TEST(keys.size() == static_cast<std::size_t>(m.num_nodes()));

      for (const char* g : {"wall", "cap_bottom", "cap_top", "all"}) {
        BOOST_REQUIRE(m.element_groups.count(g));
        BOOST_TEST(geometry_test::is_sorted_unique(m.element_groups.at(g)), g);
        BOOST_TEST(!m.element_groups.at(g).empty(), g);
      }
      // wall + caps partition the triangles; "all" is all of them
      std::vector<int> owner(m.num_triangles(), 0);
      for (const char* g : {"wall", "cap_bottom", "cap_top"})
        for (int t : m.element_groups.at(g)) ++owner[t];
      BOOST_TEST(std::count(owner.begin(), owner.end(), 1) == m.num_triangles());
      BOOST_TEST(m.element_groups.at("all").size() == static_cast<std::size_t>(m.num_triangles()));

      // caps: flat at z = 0 / z = L, inside the radius, normals -z / +z
      for (int t : m.element_groups.at("cap_bottom")) {
        const Vec3 n = geometry_test::normal(m, t);
        BOOST_TEST(n.z() < -0.999999 * n.norm());
      }
      for (int t : m.element_groups.at("cap_top")) {
        const Vec3 n = geometry_test::normal(m, t);
        BOOST_TEST(n.z() > 0.999999 * n.norm());
      }
      for (int v : geometry_test::nodes_of(m, m.element_groups.at("cap_bottom"))) {
        BOOST_TEST(std::abs(m.positions[v].z()) <= 1e-12 * L);
        BOOST_TEST(std::hypot(m.positions[v].x(), m.positions[v].y()) <= R * (1 + 1e-12));
      }
      for (int v : geometry_test::nodes_of(m, m.element_groups.at("cap_top"))) {
        BOOST_TEST(std::abs(m.positions[v].z() - L) <= 1e-12 * L);
        BOOST_TEST(std::hypot(m.positions[v].x(), m.positions[v].y()) <= R * (1 + 1e-12));
      }
      // wall: nodes on the cylinder, normals point away from the axis
      for (int v : geometry_test::nodes_of(m, m.element_groups.at("wall"))) {
        BOOST_TEST(std::abs(std::hypot(m.positions[v].x(), m.positions[v].y()) - R) <= 1e-12 * R);
        BOOST_TEST(m.positions[v].z() >= -1e-12 * L);
        BOOST_TEST(m.positions[v].z() <= L * (1 + 1e-12));
      }
      int inward = 0;
      for (int t : m.element_groups.at("wall")) {
        const Vec3 n = geometry_test::normal(m, t), c = geometry_test::centroid(m, t);
        if (n.dot(Vec3(c.x(), c.y(), 0.0)) <= 0.0) ++inward;
      }
      BOOST_TEST(inward == 0);

      BOOST_TEST(std::abs(geometry::mean_edge_length(m) / h - 1.0) < 0.2);
      BOOST_TEST(geometry::min_edge_length(m) > 0.3 * h);
    }
  }
}

BOOST_AUTO_TEST_CASE(cylinder_volume_and_area_converge_second_order) {
  const double R = 1.0, L = 2.0;
  const std::vector<double> hs{0.4, 0.2, 0.1};
  std::map<double, Mesh> meshes;
  for (double h : hs) meshes.emplace(h, geometry::make_capped_cylinder(R, L, h));
  check_second_order("cylinder volume", hs, M_PI * R * R * L, R,
                     [&](double h) { return geometry::enclosed_volume(meshes.at(h)); });
  check_second_order("cylinder area", hs, 2 * M_PI * R * L + 2 * M_PI * R * R, R,
                     [&](double h) { return geometry::total_area(meshes.at(h)); });
  // inscribed polyhedron: always smaller than the exact body
  for (double h : hs) BOOST_TEST(geometry::enclosed_volume(meshes.at(h)) < M_PI * R * R * L);
}

BOOST_AUTO_TEST_CASE(cylinder_invalid_arguments) {
  auto check = [](double R, double L, double h, const char* word) {
    BOOST_CHECK_EXCEPTION(geometry::make_capped_cylinder(R, L, h), std::invalid_argument,
                          [&](const std::invalid_argument& e) { return names(e, word); });
  };
  check(0.0, 1.0, 0.1, "radius");
  check(1.0, -1.0, 0.1, "length");
  check(1.0, 1.0, 0.0, "edge_length");
  check(0.1, 1.0, 0.2, "edge_length");  // larger than the radius
  check(1.0, 0.1, 0.2, "edge_length");  // larger than the length
}

// ---------------------------------------------------------------------------------- sphere
BOOST_AUTO_TEST_CASE(sphere_structure) {
  const double R = 0.5, h = 0.05;
  const Mesh m = geometry::make_sphere(R, h);
  BOOST_TEST_MESSAGE("sphere R=" << R << " h=" << h << ": " << m.num_nodes() << " nodes, "
                                 << m.num_triangles() << " triangles");
  std::string why;
  BOOST_TEST(geometry_test::is_closed_and_consistent(m, &why), why);
  BOOST_TEST(geometry_test::euler_characteristic(m) == 2);
  BOOST_TEST(geometry_test::all_nodes_used(m));
  BOOST_TEST(m.boundary_curves.empty());
  for (const auto& x : m.positions) BOOST_TEST(std::abs(x.norm() - R) <= 1e-12 * R);
  int inward = 0;
  for (int t = 0; t < m.num_triangles(); ++t)
    if (geometry_test::normal(m, t).dot(geometry_test::centroid(m, t)) <= 0.0) ++inward;
  BOOST_TEST(inward == 0);
  BOOST_REQUIRE(m.element_groups.count("surface"));
  BOOST_TEST(m.element_groups.at("surface").size() == static_cast<std::size_t>(m.num_triangles()));
  BOOST_TEST(std::abs(geometry::mean_edge_length(m) / h - 1.0) < 0.2);
  BOOST_TEST(geometry::min_edge_length(m) > 0.3 * h);
}

BOOST_AUTO_TEST_CASE(sphere_volume_converges_second_order) {
  const double R = 1.0;
  check_second_order("sphere volume", {0.4, 0.2, 0.1}, 4.0 / 3.0 * M_PI * R * R * R, R,
                     [&](double h) { return geometry::enclosed_volume(geometry::make_sphere(R, h)); });
}

BOOST_AUTO_TEST_CASE(sphere_invalid_arguments) {
  BOOST_CHECK_EXCEPTION(geometry::make_sphere(-1.0, 0.1), std::invalid_argument,
                        [](const std::invalid_argument& e) { return names(e, "radius"); });
  BOOST_CHECK_EXCEPTION(geometry::make_sphere(1.0, 2.0), std::invalid_argument,
                        [](const std::invalid_argument& e) { return names(e, "edge_length"); });
}

// ---------------------------------------------------------------------- structured rectangle
BOOST_AUTO_TEST_CASE(structured_rectangle) {
  const double lx = 0.3, ly = 0.1;
  const int nx = 6, ny = 4;
  const Mesh m = geometry::make_structured_rectangle(lx, ly, nx, ny);
  BOOST_TEST(m.num_nodes() == (nx + 1) * (ny + 1));
  BOOST_TEST(m.num_triangles() == 2 * nx * ny);
  BOOST_TEST(std::abs(geometry::total_area(m) - lx * ly) <= 1e-14 * lx * ly);
  BOOST_TEST(geometry_test::euler_characteristic(m) == 1);
  for (int t = 0; t < m.num_triangles(); ++t) {
    BOOST_TEST(geometry_test::normal(m, t).z() > 0.0);
    BOOST_TEST(geometry::triangle_area(m, t) == 0.5 * (lx / nx) * (ly / ny), tt::tolerance(1e-12));
  }
  for (const auto& [e, c] : geometry_test::directed_edge_counts(m)) BOOST_TEST(c == 1);

  // union jack: as many cells split along each diagonal direction
  int rising = 0, falling = 0;
  for (int c = 0; c < nx * ny; ++c) {  // the diagonal is the edge shared by the cell's triangles
    std::vector<int> shared;
    for (int v : m.triangles[2 * c])
      for (int w : m.triangles[2 * c + 1])
        if (v == w) shared.push_back(v);
    BOOST_REQUIRE(shared.size() == 2u);
    const Vec3 d = m.positions[shared[1]] - m.positions[shared[0]];
    (d.x() * d.y() > 0 ? rising : falling)++;
  }
  BOOST_TEST(rising == nx * ny / 2);
  BOOST_TEST(falling == nx * ny / 2);

  // sides: exact coordinates, node groups = boundary curve nodes, counter-clockwise curves
  struct Side {
    const char* name;
    int count;
    std::function<bool(const Vec3&)> on;
    Vec3 direction;
  };
  const std::vector<Side> sides{
      {"left", ny + 1, [](const Vec3& x) { return x.x() == 0.0; }, Vec3(0, -1, 0)},
      {"right", ny + 1, [&](const Vec3& x) { return x.x() == lx; }, Vec3(0, 1, 0)},
      {"bottom", nx + 1, [](const Vec3& x) { return x.y() == 0.0; }, Vec3(1, 0, 0)},
      {"top", nx + 1, [&](const Vec3& x) { return x.y() == ly; }, Vec3(-1, 0, 0)}};
  std::vector<std::array<int, 2>> all_curve_edges;
  for (const auto& side : sides) {
    BOOST_TEST_CONTEXT(side.name) {
      const auto& g = geometry::node_group(m, side.name);
      BOOST_TEST(g.size() == static_cast<std::size_t>(side.count));
      BOOST_TEST(geometry_test::is_sorted_unique(g));
      int on_side = 0;
      for (int v = 0; v < m.num_nodes(); ++v) on_side += side.on(m.positions[v]) ? 1 : 0;
      BOOST_TEST(on_side == side.count);
      for (int v : g) BOOST_TEST(side.on(m.positions[v]));
      const auto& curve = m.boundary_curves.at(side.name);
      BOOST_TEST(curve.size() == static_cast<std::size_t>(side.count - 1));
      BOOST_TEST((geometry::edge_nodes(curve) == g));
      for (std::size_t k = 0; k < curve.size(); ++k) {
        const Vec3 d = m.positions[curve[k][1]] - m.positions[curve[k][0]];
        BOOST_TEST(d.normalized().dot(side.direction) == 1.0, tt::tolerance(1e-14));
        if (k + 1 < curve.size()) BOOST_TEST(curve[k][1] == curve[k + 1][0]);
      }
      all_curve_edges.insert(all_curve_edges.end(), curve.begin(), curve.end());
    }
  }
  std::sort(all_curve_edges.begin(), all_curve_edges.end());
  BOOST_TEST((all_curve_edges == geometry::boundary_edges(m)));
  BOOST_TEST(m.element_groups.at("membrane").size() == static_cast<std::size_t>(m.num_triangles()));

  // a single cell
  const Mesh one = geometry::make_structured_rectangle(2.0, 3.0, 1, 1);
  BOOST_TEST(one.num_triangles() == 2);
  BOOST_TEST(geometry::total_area(one) == 6.0);
}

BOOST_AUTO_TEST_CASE(structured_rectangle_invalid_arguments) {
  auto check = [](double lx, double ly, int nx, int ny, const char* word) {
    BOOST_CHECK_EXCEPTION(geometry::make_structured_rectangle(lx, ly, nx, ny), std::invalid_argument,
                          [&](const std::invalid_argument& e) { return names(e, word); });
  };
  check(0.0, 1.0, 2, 2, "lx");
  check(1.0, -1.0, 2, 2, "ly");
  check(1.0, 1.0, 0, 2, "nx");
  check(1.0, 1.0, 2, 0, "ny");
}

BOOST_AUTO_TEST_SUITE_END()

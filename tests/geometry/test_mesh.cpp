// Mesh helpers: areas, volumes, edges, node groups, orientation repair.
#include "geometry/mesh.hpp"
#include "geometry/shapes.hpp"
#include "geometry_test_utils.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

using geometry::Mesh;
using geometry::Vec3;

namespace {

// Unit right tetrahedron (0,0,0),(1,0,0),(0,1,0),(0,0,1), outward-oriented: volume 1/6.
Mesh unit_tetrahedron() {
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

bool message_contains(const std::exception& e, const std::string& s) {
  return std::string(e.what()).find(s) != std::string::npos;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_mesh)

BOOST_AUTO_TEST_CASE(tetrahedron_measures) {
  const Mesh m = unit_tetrahedron();
  BOOST_TEST(geometry::triangle_area(m, 0) == 0.5, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(geometry::triangle_area(m, 3) == std::sqrt(3.0) / 2.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(geometry::total_area(m) == 1.5 + std::sqrt(3.0) / 2.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(geometry::enclosed_volume(m) == 1.0 / 6.0, boost::test_tools::tolerance(1e-15));
  // the enclosed volume does not depend on the origin (closed surface): shift by (3,-2,5)
  Mesh shifted = m;
  for (auto& x : shifted.positions) x += Vec3(3, -2, 5);
  BOOST_TEST(geometry::enclosed_volume(shifted) == 1.0 / 6.0, boost::test_tools::tolerance(1e-13));

  const auto edges = geometry::unique_edges(m);
  BOOST_TEST(edges.size() == 6u);
  for (const auto& e : edges) BOOST_TEST(e[0] < e[1]);
  BOOST_TEST(std::is_sorted(edges.begin(), edges.end()));
  BOOST_TEST(geometry::min_edge_length(m) == 1.0);
  BOOST_TEST(geometry::mean_edge_length(m) == (3.0 + 3.0 * std::sqrt(2.0)) / 6.0,
             boost::test_tools::tolerance(1e-15));
  BOOST_TEST(geometry::boundary_edges(m).empty());
  BOOST_TEST(geometry_test::is_closed_and_consistent(m));
  BOOST_TEST(geometry_test::euler_characteristic(m) == 2);
}

BOOST_AUTO_TEST_CASE(node_group_lookup) {
  Mesh m = unit_tetrahedron();
  m.node_groups["apex"] = {3};
  BOOST_TEST(geometry::node_group(m, "apex") == std::vector<int>{3});
  BOOST_CHECK_EXCEPTION(geometry::node_group(m, "rim"), std::invalid_argument,
                        [](const std::invalid_argument& e) { return message_contains(e, "\"rim\""); });
  BOOST_CHECK_THROW(geometry::triangle_area(m, 4), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(boundary_and_chain) {
  // two triangles forming the unit square, counter-clockwise
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto b = geometry::boundary_edges(m);
  BOOST_TEST(b.size() == 4u);
  const auto chain = geometry::chain_edges(b);
  const std::vector<std::array<int, 2>> expected{{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  BOOST_TEST((chain == expected));
  BOOST_TEST((geometry::edge_nodes(chain) == std::vector<int>{0, 1, 2, 3}));
  BOOST_TEST(geometry::total_area(m) == 1.0);
  BOOST_CHECK_THROW(geometry::chain_edges({{0, 1}, {0, 2}}), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(orient_outward_repairs_random_flips) {
  const Mesh reference = geometry::make_sphere(1.0, 0.25);
  BOOST_REQUIRE(geometry_test::is_closed_and_consistent(reference));
  BOOST_REQUIRE(geometry::enclosed_volume(reference) > 0.0);

  std::mt19937 rng(12345);
  Mesh scrambled = reference;
  int flipped = 0;
  for (auto& t : scrambled.triangles)
    if (rng() % 3 == 0) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  BOOST_REQUIRE(flipped > 10);
  BOOST_TEST(!geometry_test::is_closed_and_consistent(scrambled));
  geometry::orient_outward(scrambled);
  BOOST_TEST((scrambled.triangles == reference.triangles));

  // a fully inverted surface is turned outward again
  Mesh inverted = reference;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  BOOST_TEST(geometry::enclosed_volume(inverted) < 0.0);
  geometry::orient_outward(inverted);
  BOOST_TEST((inverted.triangles == reference.triangles));

  // two disjoint closed bodies are oriented independently
  Mesh two = unit_tetrahedron();
  for (const auto& x : unit_tetrahedron().positions) two.positions.push_back(x + Vec3(5, 0, 0));
  for (auto t : unit_tetrahedron().triangles) two.triangles.push_back({t[0] + 4, t[2] + 4, t[1] + 4});
  geometry::orient_outward(two);
  BOOST_TEST(geometry_test::is_closed_and_consistent(two));
  BOOST_TEST(geometry::enclosed_volume(two) == 2.0 / 6.0, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(orient_outward_rejects_non_manifold) {
  Mesh m = unit_tetrahedron();
  m.positions.push_back(Vec3(1, 1, 0));
  m.triangles.push_back({0, 1, 4});  // third triangle on edge (0,1)
  BOOST_CHECK_THROW(geometry::orient_outward(m), std::runtime_error);
}

BOOST_AUTO_TEST_SUITE_END()

// Locality renumbering (geometry/renumber.hpp): a permutation of nodes and triangles that keeps
// every triangle's node order, every group and compartment, and maps back exactly.
#include "geometry/renumber.hpp"
#include "geometry/shapes.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <set>

using geometry::Mesh;
using geometry::Vec3;

BOOST_AUTO_TEST_SUITE(renumber)

BOOST_AUTO_TEST_CASE(hilbert_numbering_is_a_permutation_that_maps_back) {
  const Mesh user = geometry::make_capped_cylinder(0.1, 0.3, 0.02);
  const geometry::Numbering num = geometry::hilbert_numbering(user);
  BOOST_TEST(num.user_node.size() == user.positions.size());
  BOOST_TEST(num.user_triangle.size() == user.triangles.size());
  std::vector<int> a = num.user_node, b = num.user_triangle;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  for (std::size_t i = 0; i < a.size(); ++i) BOOST_TEST(a[i] == int(i));
  for (std::size_t i = 0; i < b.size(); ++i) BOOST_TEST(b[i] == int(i));
  const Mesh m = geometry::renumbered(user, num);
  // the same triangles, node order kept (orientation and element frames unchanged)
  for (int t = 0; t < m.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      BOOST_TEST(num.user_node[m.triangles[t][k]] == user.triangles[num.user_triangle[t]][k]);
      BOOST_TEST((m.positions[m.triangles[t][k]] == user.positions[user.triangles[num.user_triangle[t]][k]]));
    }
  // back to the user's order exactly
  BOOST_TEST((geometry::positions_to_user(m.positions, num) == user.positions));
  BOOST_TEST((geometry::triangles_to_user(m.triangles, num) == user.triangles));
  std::vector<double> data(3 * m.num_nodes());
  for (int i = 0; i < m.num_nodes(); ++i)
    for (int c = 0; c < 3; ++c) data[3 * i + c] = m.positions[i][c];
  BOOST_TEST((geometry::node_data_to_user(data, 3, num) == geometry::flat_positions(user.positions)));
  // groups and compartments: the same sets, and the same volumes
  for (const auto& [name, g] : user.element_groups) {
    std::set<int> mapped;
    for (int t : m.element_groups.at(name)) mapped.insert(num.user_triangle[t]);
    BOOST_TEST((mapped == std::set<int>(g.begin(), g.end())));
  }
  for (const auto& [name, c] : user.compartments)
    BOOST_TEST(geometry::compartment_volume(m, m.compartments.at(name), m.positions) ==
                   geometry::compartment_volume(user, c, user.positions),
               boost::test_tools::tolerance(1e-13));
  BOOST_TEST(geometry::total_area(m) == geometry::total_area(user), boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(hilbert_order_brings_the_nodes_of_a_triangle_together) {
  // a gmsh disc: the frontal mesher's numbering scatters neighbours; the curve gathers them
  const Mesh user = geometry::make_disc(1.0, 0.01);
  const Mesh m = geometry::renumbered(user, geometry::hilbert_numbering(user));
  const double before = geometry::median_index_spread(user), after = geometry::median_index_spread(m);
  BOOST_TEST_MESSAGE("median index spread " << before << " -> " << after << " (" << user.num_nodes() << " nodes)");
  BOOST_TEST(after < 0.01 * user.num_nodes());
  BOOST_TEST(after <= before);
  // nodes by first touch: a sweep over the triangles meets the node indices in increasing order
  int next = 0;
  bool monotone = true;
  for (const auto& t : m.triangles)
    for (int n : t) {
      if (n > next) monotone = false;
      if (n == next) ++next;
    }
  BOOST_TEST(monotone);
  BOOST_TEST(next == m.num_nodes());
}

BOOST_AUTO_TEST_SUITE_END()

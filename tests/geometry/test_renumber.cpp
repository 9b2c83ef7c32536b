// Locality renumbering (geometry/renumber.hpp): a permutation of nodes and triangles that keeps
// every triangle's node order, every group and compartment, and maps back exactly.
#include "geometry/renumber.hpp"
#include "geometry/shapes.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <set>
#include <stdexcept>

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

// Nodes appended after the mesh's (a model's cable nodes) keep their index in both numberings, and
// an array that does not cover every node or triangle of a numbering is refused rather than left
// partly zero.
BOOST_AUTO_TEST_CASE(appended_nodes_keep_their_index_and_short_arrays_are_refused) {
  const Mesh user = geometry::make_disc(1.0, 0.2);
  geometry::Numbering num = geometry::hilbert_numbering(user);
  const int n = user.num_nodes();
  std::vector<double> short_data(3 * (n + 2), 1.0);
  BOOST_CHECK_THROW(geometry::node_data_to_user(short_data, 3, num), std::invalid_argument);
  BOOST_CHECK_THROW(geometry::triangle_data_to_user(std::vector<double>(user.num_triangles() + 1), 1, num), std::invalid_argument);
  std::vector<Vec3> x = user.positions;
  x.push_back(Vec3(0, 0, 1));
  x.push_back(Vec3(0, 0, 2));
  BOOST_CHECK_THROW(geometry::to_solver_order(x, num), std::invalid_argument);
  geometry::append_nodes(num, n + 2);
  BOOST_TEST(num.to_user_node(n) == n);
  BOOST_TEST(num.to_solver_node(n + 1) == n + 1);
  const std::vector<Vec3> xs = geometry::to_solver_order(x, num);
  BOOST_TEST((xs[n + 1] == Vec3(0, 0, 2)));
  BOOST_TEST((geometry::positions_to_user(xs, num) == x));
  for (int i = 0; i < n + 2; ++i) short_data[3 * i] = i;
  const std::vector<double> u = geometry::node_data_to_user(short_data, 3, num);
  for (int i = 0; i < n + 2; ++i) BOOST_TEST(u[3 * num.to_user_node(i)] == i);
  BOOST_CHECK_THROW(geometry::append_nodes(num, n), std::invalid_argument);
  geometry::Numbering none;  // the identity stays the identity
  geometry::append_nodes(none, n + 2);
  BOOST_TEST(none.identity());
}

BOOST_AUTO_TEST_SUITE_END()

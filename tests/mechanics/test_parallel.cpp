// Deterministic threads (mechanics/parallel.hpp): the coloured block schedule and the blocked sums.
#include "geometry/renumber.hpp"
#include "geometry/shapes.hpp"
#include "mechanics/follower_pressure.hpp"
#include "mechanics/parallel.hpp"

#include <boost/test/unit_test.hpp>

#include <cstring>
#include <map>
#include <set>

BOOST_AUTO_TEST_SUITE(parallel)

BOOST_AUTO_TEST_CASE(blocks_of_one_colour_share_no_node) {
  for (bool renumber : {false, true}) {
    geometry::Mesh m = geometry::make_disc(1.0, 0.02);
    if (renumber) m = geometry::renumbered(m, geometry::hilbert_numbering(m));
    const mechanics::ScatterSchedule s = mechanics::make_scatter_schedule(m.triangles);
    BOOST_TEST(s.blocks.size() == std::size_t((m.num_triangles() + mechanics::kBlock - 1) / mechanics::kBlock));
    std::set<int> seen;
    for (int c = 0; c < s.num_colors(); ++c) {
      std::map<int, int> owner;  // node -> block of this colour
      for (int k = s.color_begin[c]; k < s.color_begin[c + 1]; ++k) {
        const int b = s.blocks[k];
        BOOST_TEST(seen.insert(b).second);
        for (int t = b * mechanics::kBlock; t < std::min(m.num_triangles(), (b + 1) * mechanics::kBlock); ++t)
          for (int n : m.triangles[t]) {
            const auto it = owner.emplace(n, b).first;
            BOOST_TEST(it->second == b);
          }
      }
    }
    BOOST_TEST_MESSAGE((renumber ? "hilbert" : "gmsh") << " order: " << s.blocks.size() << " blocks, " << s.num_colors()
                                                       << " colours");
    if (renumber) BOOST_TEST(s.num_colors() <= 8);
  }
}

BOOST_AUTO_TEST_CASE(pressure_and_volume_are_the_same_bytes_on_any_thread_count) {
  geometry::Mesh m = geometry::make_sphere(1.0, 0.03);
  m = geometry::renumbered(m, geometry::hilbert_numbering(m));
  const mechanics::ScatterSchedule s = mechanics::make_scatter_schedule(m.triangles);
  std::vector<double> x = geometry::flat_positions(m.positions);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] *= 1 + 1e-3 * std::sin(double(i));
  mechanics::set_parallel_min(0);
  std::vector<std::vector<double>> f;
  std::vector<double> v;
  for (int threads : {1, 2, 3}) {
    mechanics::set_threads(threads);
    f.emplace_back(x.size(), 0.0);
    mechanics::add_pressure_forces(m.triangles, s, 1234.5, x.data(), f.back().data());
    v.push_back(mechanics::enclosed_volume(m.triangles, x.data()));
  }
  mechanics::set_threads(0);
  mechanics::set_parallel_min(16384);
  for (std::size_t k = 1; k < f.size(); ++k) {
    BOOST_TEST(std::memcmp(f[0].data(), f[k].data(), 8 * x.size()) == 0);
    BOOST_TEST(std::memcmp(&v[0], &v[k], 8) == 0);
  }
  // and the same physics as the plain serial loop (to round-off)
  std::vector<double> g(x.size(), 0.0);
  mechanics::add_pressure_forces(m.triangles, 1234.5, x.data(), g.data());
  double d = 0, scale = 0;
  for (std::size_t i = 0; i < g.size(); ++i) d = std::max(d, std::abs(g[i] - f[0][i])), scale = std::max(scale, std::abs(g[i]));
  BOOST_TEST(d <= 1e-13 * scale);
  BOOST_TEST(v[0] == 4.0 / 3.0 * M_PI, boost::test_tools::tolerance(1e-2));
}

BOOST_AUTO_TEST_SUITE_END()

// The tree broad phase against the brute-force O(n^2) loops on a crumpled sheet of a few hundred
// triangles: the same candidates in the same order, hence the same forces to the last bit (with
// and without a skin, with ring exclusions, for far-apart parts and for loose nodes that belong
// to no triangle), and no heap allocation in the steady state (with and without the Verlet list).
#include "contact/contact_model.hpp"
#include "contact_test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <tuple>
#include <vector>

// Counting global allocation (only while g_count_allocations is set).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
// Every form that pairs with the deletes above comes from malloc too: a library's nothrow or
// array new left to the runtime (ASan's) would be freed here by free() (ASan:
// alloc-dealloc-mismatch, libfreeimage at exit).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

using contact::ContactModel;
using contact::ContactParams;
using geometry::Mesh;

namespace {

using contact_test::PairKey;
using contact_test::sorted_pairs;

}  // namespace

BOOST_AUTO_TEST_SUITE(contact_broad_phase)

namespace {
// Same stored terms in the same order, so every force and figure equal to the last bit.
void expect_identical(ContactModel& tree, ContactModel& brute, const std::vector<double>& x) {
  std::vector<double> ft(x.size(), 0.0), fb(x.size(), 0.0);
  tree.add_forces(x.data(), nullptr, ft.data());
  brute.add_forces(x.data(), nullptr, fb.data());
  BOOST_TEST(brute.stats().active_pairs() > 50);
  BOOST_TEST(tree.stats().stored_point_triangle_candidates == brute.stats().stored_point_triangle_candidates);
  BOOST_TEST(tree.stats().stored_edge_edge_candidates == brute.stats().stored_edge_edge_candidates);
  BOOST_TEST(tree.stats().box_point_triangle_candidates == brute.stats().box_point_triangle_candidates);
  BOOST_TEST(tree.stats().box_edge_edge_candidates == brute.stats().box_edge_edge_candidates);
  BOOST_TEST(tree.stats().point_edge_candidates == brute.stats().point_edge_candidates);
  BOOST_TEST(tree.stats().point_point_candidates == brute.stats().point_point_candidates);
  BOOST_TEST((sorted_pairs(tree) == sorted_pairs(brute)));
  BOOST_TEST(tree.stats().penalty_energy == brute.stats().penalty_energy);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < fb.size(); ++i) differ += ft[i] != fb[i];
  BOOST_TEST(differ == 0u);
}
}  // namespace

BOOST_AUTO_TEST_CASE(tree_finds_the_pairs_of_brute_force_in_its_order) {
  const int n = 12;  // 288 triangles
  const double l = 1.0 / n;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::vector<double> x = contact_test::crumpled_positions(sheet, l, 0.4 * l, seed);
    for (int rings : {0, 2})
      for (double skin : {0.0, 0.3}) {
        ContactParams p;
        p.thickness = 0.4 * l;
        p.stiffness = 1e3;
        p.damping_ratio = 0;
        p.exclude_rings = rings;
        p.skin = skin * p.thickness;
        ContactParams pb = p;
        pb.broad_phase = contact::BroadPhase::brute_force;
        ContactModel tree(sheet, p), brute(sheet, pb);
        BOOST_TEST_CONTEXT("seed " << seed << " rings " << rings << " skin " << skin << " h*") {
          expect_identical(tree, brute, x);
          BOOST_TEST(brute.stats().edge_edge_pairs > 50);
        }
        if (seed == 1 && skin == 0)
          std::printf("[contact] crumpled sheet (%d triangles, rings %d): %d pt + %d ee active, candidates "
                      "%zu pt + %zu ee (brute-force box tests %zu + %zu)\n",
                      sheet.num_triangles(), rings, tree.stats().point_triangle_pairs, tree.stats().edge_edge_pairs,
                      tree.stats().point_triangle_candidates, tree.stats().edge_edge_candidates,
                      static_cast<std::size_t>(sheet.num_nodes()) * sheet.num_triangles(),
                      tree.edges().size() * (tree.edges().size() - 1) / 2);
      }
  }
}

BOOST_AUTO_TEST_CASE(no_allocation_in_the_steady_state) {
  const int n = 12;
  const double l = 1.0 / n;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  std::vector<double> x = contact_test::crumpled_positions(sheet, l, 0.4 * l, 5);
  std::vector<double> v(x.size(), 0.01), f(x.size(), 0.0);
  ContactParams p;
  p.thickness = 0.4 * l;
  p.friction = 0.3;
  ContactModel model(sheet, p);
  model.set_masses(std::vector<double>(sheet.num_nodes(), 1e-3));
  model.add_forces(x.data(), v.data(), f.data());  // buffers grow here
  // the same and a slightly moved configuration: no allocation
  g_allocations = 0;
  g_count_allocations = true;
  model.add_forces(x.data(), v.data(), f.data());
  for (double& q : x) q *= 1.0 + 1e-6;
  model.add_forces(x.data(), v.data(), f.data());
  g_count_allocations = false;
  BOOST_TEST(model.stats().active_pairs() > 50);
  BOOST_TEST(g_allocations.load() == 0);
  // Verlet list: reuse and rebuild (after the first rebuild at this size) allocate nothing
  p.skin = 0.5 * p.thickness;
  ContactModel skin(sheet, p);
  skin.set_masses(std::vector<double>(sheet.num_nodes(), 1e-3));
  skin.add_forces(x.data(), v.data(), f.data());
  g_allocations = 0;
  g_count_allocations = true;
  skin.add_forces(x.data(), v.data(), f.data());  // reuse
  const bool reused = !skin.stats().broad_phase_rebuilt;
  for (double& q : x) q *= 1.0 + 1e-6;
  skin.add_forces(x.data(), v.data(), f.data());
  skin.invalidate_candidates();
  skin.add_forces(x.data(), v.data(), f.data());  // rebuild
  const bool rebuilt = skin.stats().broad_phase_rebuilt;
  g_count_allocations = false;
  BOOST_TEST(reused);
  BOOST_TEST(rebuilt);
  BOOST_TEST(skin.stats().active_pairs() > 50);
  BOOST_TEST(g_allocations.load() == 0);
}

// Two crumpled sheets 1000 units apart along x (a tree node holds both only at the root), and 30
// loose nodes (in no triangle, as cable nodes are) scattered through the first sheet: the tree
// finds the pairs of brute force, in its order, and the loose nodes touch the sheet.
BOOST_AUTO_TEST_CASE(far_apart_parts_and_loose_nodes_match_brute_force) {
  const int n = 10;
  const double l = 1.0 / n;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  Mesh two = contact_test::merge(sheet, sheet);
  std::vector<double> x = contact_test::crumpled_positions(sheet, l, 0.4 * l, 1);
  const std::vector<double> y = contact_test::crumpled_positions(sheet, l, 0.4 * l, 2);
  for (std::size_t i = 0; i < y.size(); ++i) x.push_back(y[i] + (i % 3 == 0 ? 1000.0 : 0.0));
  for (int k = 0; k < 30; ++k) {  // loose nodes near the first sheet's nodes, lifted by 0.1 h*
    const int a = (37 * k) % sheet.num_nodes();
    two.positions.push_back(two.positions[a]);
    x.push_back(x[3 * a]), x.push_back(x[3 * a + 1]), x.push_back(x[3 * a + 2] + 0.04 * l);
  }
  ContactParams p;
  p.thickness = 0.4 * l;
  p.damping_ratio = 0;
  for (double skin : {0.0, 0.2 * l}) {
    p.skin = skin;
    ContactParams pb = p;
    pb.broad_phase = contact::BroadPhase::brute_force;
    ContactModel tree(two, p), brute(two, pb);
    BOOST_TEST_CONTEXT("skin " << skin) {
      expect_identical(tree, brute, x);
      int loose = 0;
      for (const auto& a : tree.active_pairs())
        loose += a.kind == contact::PairKind::point_triangle && a.first >= 2 * sheet.num_nodes();
      BOOST_TEST(loose >= 30);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()

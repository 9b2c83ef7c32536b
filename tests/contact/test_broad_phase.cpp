// The spatial-hash broad phase against the brute-force O(n^2) loops on a crumpled sheet of a few
// hundred triangles (same candidates, same active pairs, several cell sizes; also with a skin
// and in a sparse configuration that falls back to the spatial hash), and no heap allocation
// in the steady state (with and without the Verlet list).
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

BOOST_AUTO_TEST_CASE(hash_finds_the_same_pairs_as_brute_force) {
  const int n = 12;  // 288 triangles
  const double l = 1.0 / n;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::vector<double> x = contact_test::crumpled_positions(sheet, l, 0.4 * l, seed);
    for (int rings : {0, 2}) {
      ContactParams p;
      p.thickness = 0.4 * l;
      p.stiffness = 1e3;
      p.damping_ratio = 0;
      p.exclude_rings = rings;
      p.broad_phase = contact::BroadPhase::brute_force;
      ContactModel brute(sheet, p);
      std::vector<double> fb(x.size(), 0.0);
      brute.add_forces(x.data(), nullptr, fb.data());
      const auto ref = sorted_pairs(brute);
      for (double cell : {0.25, 1.0, 3.0}) {
        p.broad_phase = contact::BroadPhase::spatial_hash;
        p.cell_factor = cell;
        BOOST_TEST_CONTEXT("seed " << seed << " rings " << rings << " cell_factor " << cell << ", skin 0.3 h*") {
          // with a skin: the stored list equals brute force with the same skin
          ContactParams ps = p, pb = p;
          ps.skin = pb.skin = 0.3 * p.thickness;
          pb.broad_phase = contact::BroadPhase::brute_force;
          ContactModel hs(sheet, ps), bs(sheet, pb);
          std::vector<double> f1(x.size(), 0.0), f2(x.size(), 0.0);
          hs.add_forces(x.data(), nullptr, f1.data());
          bs.add_forces(x.data(), nullptr, f2.data());
          BOOST_TEST(!hs.stats().used_hash_fallback);
          BOOST_TEST(hs.stats().stored_point_triangle_candidates == bs.stats().stored_point_triangle_candidates);
          BOOST_TEST(hs.stats().stored_edge_edge_candidates == bs.stats().stored_edge_edge_candidates);
          BOOST_TEST(hs.stats().stored_edge_edge_candidates > brute.stats().edge_edge_candidates);
          BOOST_TEST(hs.stats().stored_point_triangle_candidates > brute.stats().point_triangle_candidates);
          BOOST_TEST(hs.stats().point_edge_candidates == bs.stats().point_edge_candidates);
          BOOST_TEST(hs.stats().point_point_candidates == bs.stats().point_point_candidates);
          BOOST_TEST((sorted_pairs(hs) == ref));
        }
        ContactModel hash(sheet, p);
        std::vector<double> fh(x.size(), 0.0);
        hash.add_forces(x.data(), nullptr, fh.data());
        BOOST_TEST_CONTEXT("seed " << seed << " rings " << rings << " cell_factor " << cell) {
          BOOST_TEST(brute.stats().point_triangle_pairs > 50);
          BOOST_TEST(brute.stats().edge_edge_pairs > 50);
          BOOST_TEST(hash.stats().point_triangle_candidates == brute.stats().point_triangle_candidates);
          BOOST_TEST(hash.stats().edge_edge_candidates == brute.stats().edge_edge_candidates);
          BOOST_TEST((sorted_pairs(hash) == ref));
          double dmax = 0;
          for (std::size_t i = 0; i < fb.size(); ++i) dmax = std::max(dmax, std::abs(fb[i] - fh[i]));
          BOOST_TEST(dmax <= 1e-12 * brute.stats().max_normal_force);
        }
        if (seed == 1 && cell == 1.0)
          std::printf("[contact] crumpled sheet (%d triangles, rings %d): %d pt + %d ee active, candidates "
                      "%zu pt + %zu ee (brute-force box tests %zu + %zu)\n",
                      sheet.num_triangles(), rings, hash.stats().point_triangle_pairs, hash.stats().edge_edge_pairs,
                      hash.stats().point_triangle_candidates, hash.stats().edge_edge_candidates,
                      static_cast<std::size_t>(sheet.num_nodes()) * sheet.num_triangles(),
                      hash.edges().size() * (hash.edges().size() - 1) / 2);
      }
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

// A sparse configuration (two crumpled sheets 1000 units apart): the dense grid would need too
// many cells, the broad phase falls back to the spatial hash and still equals brute force.
BOOST_AUTO_TEST_CASE(sparse_configuration_uses_the_hash_and_matches_brute_force) {
  const int n = 10;
  const double l = 1.0 / n;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  const Mesh two = contact_test::merge(sheet, sheet);
  std::vector<double> x = contact_test::crumpled_positions(sheet, l, 0.4 * l, 1);
  const std::vector<double> y = contact_test::crumpled_positions(sheet, l, 0.4 * l, 2);
  for (std::size_t i = 0; i < y.size(); ++i) x.push_back(y[i] + (i % 3 == 0 ? 1000.0 : 0.0));
  ContactParams p;
  p.thickness = 0.4 * l;
  p.damping_ratio = 0;
  for (double skin : {0.0, 0.2 * l}) {
    p.skin = skin;
    p.broad_phase = contact::BroadPhase::brute_force;
    ContactModel brute(two, p);
    std::vector<double> fb(x.size(), 0.0), fh(x.size(), 0.0);
    brute.add_forces(x.data(), nullptr, fb.data());
    p.broad_phase = contact::BroadPhase::spatial_hash;
    ContactModel hash(two, p);
    hash.add_forces(x.data(), nullptr, fh.data());
    BOOST_TEST_CONTEXT("skin " << skin) {
      BOOST_TEST(hash.stats().used_hash_fallback);
      BOOST_TEST(!brute.stats().used_hash_fallback);
      BOOST_TEST(brute.stats().active_pairs() > 50);
      BOOST_TEST(hash.stats().stored_point_triangle_candidates == brute.stats().stored_point_triangle_candidates);
      BOOST_TEST(hash.stats().stored_edge_edge_candidates == brute.stats().stored_edge_edge_candidates);
      BOOST_TEST(hash.stats().point_triangle_candidates == brute.stats().point_triangle_candidates);
      BOOST_TEST((sorted_pairs(hash) == sorted_pairs(brute)));
      double dmax = 0;
      for (std::size_t i = 0; i < fb.size(); ++i) dmax = std::max(dmax, std::abs(fb[i] - fh[i]));
      BOOST_TEST(dmax <= 1e-12 * brute.stats().max_normal_force);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()

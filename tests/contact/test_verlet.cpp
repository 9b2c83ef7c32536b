// The Verlet (skin) candidate list: over a moving crumpled sheet the skin model finds the same
// candidates and active pairs and the same forces (1e-12) as the model that rebuilds the broad
// phase every call, rebuilds only when a node has moved by more than skin/2 since the last
// rebuild, and rebuilds on request (invalidate_candidates, set_params). Also the uniform grid
// (each point inside a query box exactly once).
#include "contact/contact_model.hpp"
#include "contact_test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <vector>

using contact::ContactModel;
using contact::ContactParams;
using geometry::Mesh;

namespace {

using contact_test::PairKey;
using contact_test::sorted_pairs;

double max_abs(const std::vector<double>& a) {
  double m = 0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(contact_verlet)

BOOST_AUTO_TEST_CASE(skin_list_equals_rebuild_every_call_on_a_moving_sheet) {
  const int n = 12;  // 288 triangles
  const double l = 1.0 / n, h = 0.4 * l;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  for (int rings : {0, 2}) {
    for (auto bp : {contact::BroadPhase::box_tree, contact::BroadPhase::brute_force})
    for (bool adaptive : {false, true}) {
      std::vector<double> x = contact_test::crumpled_positions(sheet, l, h, 7 + rings);
      std::mt19937 gen(11);
      std::uniform_real_distribution<double> u(-1, 1);
      std::vector<double> v(x.size()), mass(sheet.num_nodes());
      for (double& q : v) q = 0.05 * u(gen);
      for (double& q : mass) q = 1e-3 * (1.5 + u(gen));
      ContactParams p;
      p.thickness = h;
      p.stiffness = 2e3;
      p.damping_ratio = 0.6;
      p.friction = 0.3;
      p.exclude_rings = rings;
      p.broad_phase = bp;
      ContactModel every(sheet, p);
      p.skin = adaptive ? 2 * h : contact::recommended_skin(h);
      p.adaptive_skin = adaptive;  // then the skin of each list is chosen in [0.5 h*, skin]
      ContactModel skin(sheet, p);
      double list_skin = p.skin;   // of the list the call finds
      every.set_masses(mass);
      skin.set_masses(mass);
      const int steps = 120;
      int rebuilt_calls = 0, compared_pairs = 0;
      std::vector<double> dir(x.size());
      for (double& q : dir) q = u(gen);
      for (int s = 0; s < steps; ++s) {
        // random walk of 0.02 h* per axis plus a drift of 0.01 h* (reversing every 40 calls),
        // and at call 60 a jump of 0.6 h* of one node (more than skin/2 in one call)
        const double sgn = (s / 40) % 2 == 0 ? 1.0 : -1.0;
        for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.02 * h * u(gen) + 0.01 * h * sgn * dir[i];
        if (s == 60) x[3 * 40 + 2] += 0.6 * h;
        std::vector<double> fe(x.size(), 0.0), fs(x.size(), 0.0);
        every.add_forces(x.data(), v.data(), fe.data());
        const long before = skin.broad_phase_rebuilds();
        skin.add_forces(x.data(), v.data(), fs.data());
        const auto& se = every.stats();
        const auto& ss = skin.stats();
        BOOST_TEST_CONTEXT("rings " << rings << " broad phase " << static_cast<int>(bp) << " adaptive " << adaptive
                                    << " call " << s) {
          BOOST_TEST(ss.broad_phase_rebuilt == (skin.broad_phase_rebuilds() == before + 1));
          if (ss.broad_phase_rebuilt) {
            ++rebuilt_calls;
            BOOST_TEST((s == 0 || ss.max_displacement > 0.5 * list_skin));
          } else {
            BOOST_TEST(ss.max_displacement <= 0.5 * list_skin);
          }
          BOOST_TEST(ss.list_skin <= p.skin);
          BOOST_TEST(ss.list_skin >= (adaptive ? std::min(0.5 * h, p.skin) : p.skin));
          list_skin = ss.list_skin;
          if (s == 60) BOOST_TEST(ss.broad_phase_rebuilt);
          BOOST_TEST(se.broad_phase_rebuilt);
          // the skin list holds every term within h* + skin of the last rebuild, the every-call
          // list the terms within h* now: a superset
          BOOST_TEST(ss.stored_point_triangle_candidates >= se.stored_point_triangle_candidates);
          BOOST_TEST(ss.stored_edge_edge_candidates >= se.stored_edge_edge_candidates);
          BOOST_TEST(ss.point_edge_candidates >= se.point_edge_candidates);
          BOOST_TEST(ss.point_point_candidates >= se.point_point_candidates);
          BOOST_TEST(se.stored_point_triangle_candidates == se.point_triangle_candidates);
          BOOST_TEST((sorted_pairs(skin) == sorted_pairs(every)));
          const double fmax = std::max(max_abs(fe), 1e-300);
          double dmax = 0;
          for (std::size_t i = 0; i < fe.size(); ++i) dmax = std::max(dmax, std::abs(fe[i] - fs[i]));
          BOOST_TEST(dmax <= 1e-12 * fmax);
          BOOST_TEST(ss.penalty_energy == se.penalty_energy, boost::test_tools::tolerance(1e-12));
          BOOST_TEST(ss.dissipated_power == se.dissipated_power, boost::test_tools::tolerance(1e-12));
          BOOST_TEST(ss.max_normal_force == se.max_normal_force, boost::test_tools::tolerance(1e-12));
          compared_pairs += se.active_pairs();
        }
      }
      BOOST_TEST(every.broad_phase_rebuilds() == steps);
      BOOST_TEST(rebuilt_calls == skin.broad_phase_rebuilds());
      BOOST_TEST(rebuilt_calls >= 3);           // it does rebuild (drift 0.01 h*/call, skin/2 = 0.25 h*)
      BOOST_TEST(rebuilt_calls <= steps / 5);   // ... but rarely
      BOOST_TEST(compared_pairs > 100 * steps);
      if (rings == 0 && bp == contact::BroadPhase::box_tree)
        std::printf("[contact] skin %s, crumpled sheet moving %d calls: %d rebuilds, %d active pairs per call, "
                    "stored candidates %zu pt + %zu ee vs %zu + %zu within h*\n",
                    adaptive ? "adaptive <= 2 h*" : "0.5 h*", steps, rebuilt_calls, compared_pairs / steps, skin.stats().stored_point_triangle_candidates,
                    skin.stats().stored_edge_edge_candidates, every.stats().point_triangle_candidates,
                    every.stats().edge_edge_candidates);
    }
  }
}

// The adaptive skin on a coarse stack with a thin h* (the stowed membranes' regime: edges
// ~100 h*, layers 1.5 h* apart): the largest skin l/4 reaches ~16 layers and stores them all; the
// adaptive list keeps its skin near the layer gap, stores a fraction of that, rebuilds rarely at
// a slow drift, and gives the same active terms and forces.
BOOST_AUTO_TEST_CASE(adaptive_skin_stores_the_near_layers_only) {
  const int n = 6, layers = 20;
  const double l = 1.0 / n, h = 0.01 * l, gap = 1.5 * h;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  Mesh stack;
  std::vector<double> x;
  for (int k = 0; k < layers; ++k) {
    const int base = stack.num_nodes();
    for (const auto& q : sheet.positions) {
      stack.positions.push_back(q);
      x.insert(x.end(), {q.x() + (k % 2) * 0.37 * l, q.y() + (k % 2) * 0.61 * l, k * gap});
    }
    for (const auto& t : sheet.triangles) stack.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  ContactParams p;
  p.thickness = h;
  p.stiffness = 1e3;
  p.damping_ratio = 0;
  p.skin = 0.25 * l;  // the scenes' largest skin until 2026-12-22, l_mean / 4 (now l_mean / 2)
  ContactModel fixed(stack, p);
  p.adaptive_skin = true;
  ContactModel adaptive(stack, p);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> dir(x.size());
  for (double& q : dir) q = u(gen);
  std::size_t stored_fixed = 0, stored_adaptive = 0;
  const int calls = 200;
  for (int c = 0; c < calls; ++c) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.02 * h * dir[i];  // a drift of 0.02 h*/call per axis
    std::vector<double> ff(x.size(), 0.0), fa(x.size(), 0.0);
    fixed.add_forces(x.data(), nullptr, ff.data());
    adaptive.add_forces(x.data(), nullptr, fa.data());
    BOOST_TEST_CONTEXT("call " << c) {
      BOOST_TEST((sorted_pairs(fixed) == sorted_pairs(adaptive)));
      double dmax = 0;
      for (std::size_t i = 0; i < ff.size(); ++i) dmax = std::max(dmax, std::abs(ff[i] - fa[i]));
      BOOST_TEST(dmax <= 1e-12 * std::max(max_abs(ff), 1e-300));
    }
    stored_fixed += fixed.stats().stored_point_triangle_candidates + fixed.stats().stored_edge_edge_candidates;
    stored_adaptive += adaptive.stats().stored_point_triangle_candidates + adaptive.stats().stored_edge_edge_candidates;
  }
  std::printf("[contact] adaptive skin, %d layers 1.5 h* apart, edges %g h*: stored terms per call %zu (skin l/4) vs %zu "
              "(adaptive, skin now %.3g h*); rebuilds %ld vs %ld\n",
              layers, l / h, stored_fixed / calls, stored_adaptive / calls, adaptive.stats().list_skin / h,
              fixed.broad_phase_rebuilds(), adaptive.broad_phase_rebuilds());
  BOOST_TEST(stored_adaptive * 4 < stored_fixed);
  BOOST_TEST(adaptive.stats().list_skin < 2 * gap);
  BOOST_TEST(adaptive.broad_phase_rebuilds() <= calls / 4);
}

BOOST_AUTO_TEST_CASE(rebuild_rules) {
  const int n = 8;
  const double l = 1.0 / n, h = 0.4 * l;
  const Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  std::vector<double> x = contact_test::crumpled_positions(sheet, l, h, 3);
  std::vector<double> f(x.size(), 0.0);
  ContactParams p;
  p.thickness = h;
  p.damping_ratio = 0;
  // skin 0 (default): every call rebuilds, no displacement tracking
  ContactModel every(sheet, p);
  for (int i = 0; i < 3; ++i) every.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(every.broad_phase_rebuilds() == 3);
  BOOST_TEST(every.stats().broad_phase_rebuilt);
  BOOST_TEST(every.stats().max_displacement == 0.0);
  // skin: first call builds, unchanged positions reuse, a move of just under skin/2 reuses, a
  // move beyond skin/2 (measured from the last rebuild, not the last call) rebuilds
  p.skin = 0.5 * h;
  ContactModel skin(sheet, p);
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 1);
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 1);
  BOOST_TEST(!skin.stats().broad_phase_rebuilt);
  BOOST_TEST(skin.stats().active_pairs() == every.stats().active_pairs());
  x[7] += 0.2 * h;
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 1);
  BOOST_TEST(skin.stats().max_displacement == 0.2 * h, boost::test_tools::tolerance(1e-9));
  x[7] += 0.1 * h;  // 0.3 h from the rebuild positions > 0.25 h
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 2);
  BOOST_TEST(skin.stats().broad_phase_rebuilt);
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 2);
  // on request
  skin.invalidate_candidates();
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 3);
  ContactParams q = p;
  q.thickness = 1.2 * h;  // new parameters invalidate the list
  skin.set_params(q);
  skin.add_forces(x.data(), nullptr, f.data());
  BOOST_TEST(skin.broad_phase_rebuilds() == 4);
  // non-finite positions are refused with or without skin
  std::vector<double> bad = x;
  bad[5] = std::nan("");
  BOOST_CHECK_THROW(skin.add_forces(bad.data(), nullptr, f.data()), std::invalid_argument);
  BOOST_CHECK_THROW(every.add_forces(bad.data(), nullptr, f.data()), std::invalid_argument);
  // parameter check
  ContactParams r;
  r.skin = -1e-3;
  BOOST_CHECK_THROW(r.validate(), std::invalid_argument);
  r.skin = std::numeric_limits<double>::infinity();
  BOOST_CHECK_THROW(r.validate(), std::invalid_argument);
  BOOST_TEST(contact::recommended_skin(0.2) == 0.1);
}

// The tree's self-overlap query against the O(n^2) loop: every overlapping pair exactly once, for
// random boxes, after a refit (small motion), after a rebuild forced by spreading the boxes
// apart, with duplicate and point boxes, and for 0 and 1 boxes.
BOOST_AUTO_TEST_CASE(box_tree_reports_each_overlapping_pair_once) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 1500;
  std::vector<contact::Box> boxes(n);
  for (auto& b : boxes)
    for (int m = 0; m < 3; ++m) {
      const double c = (m == 0 ? 3.0 : m == 1 ? 1.0 : 0.1) * u(gen), w = 0.06 * (u(gen) + 1);
      b.lo[m] = c - w, b.hi[m] = c + w;
    }
  boxes[1] = boxes[0];                                      // a duplicate
  for (int m = 0; m < 3; ++m) boxes[2].hi[m] = boxes[2].lo[m];  // a point
  contact::BoxTree tree;
  std::vector<int> count(static_cast<std::size_t>(n) * n);
  auto check = [&](const char* what) {
    std::fill(count.begin(), count.end(), 0);
    long reported = 0;
    bool ordered = true;
    tree.for_each_overlapping_pair([&](int i, int j) {
      ordered = ordered && i != j;
      ++count[static_cast<std::size_t>(std::min(i, j)) * n + std::max(i, j)];
      ++reported;
    });
    long expected = 0, wrong = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const bool o = contact::overlap(boxes[i], boxes[j]);
        expected += o;
        wrong += count[static_cast<std::size_t>(i) * n + j] != (o ? 1 : 0);
      }
    BOOST_TEST_CONTEXT(what) {
      BOOST_TEST(ordered);
      BOOST_TEST(wrong == 0);
      BOOST_TEST(reported == expected);
      BOOST_TEST(expected > n);
    }
  };
  tree.update(boxes.data(), boxes.size());
  BOOST_TEST(tree.topology_builds() == 1);
  check("built");
  for (auto& b : boxes)
    for (int m = 0; m < 3; ++m) {
      const double d = 0.01 * u(gen);
      b.lo[m] += d, b.hi[m] += d;
    }
  tree.update(boxes.data(), boxes.size());
  BOOST_TEST(tree.topology_builds() == 1);  // refitted only
  check("refitted");
  // each box swaps places with a random other: every node of the old tree spans the whole set
  std::shuffle(boxes.begin() + 3, boxes.end(), gen);
  tree.update(boxes.data(), boxes.size());
  BOOST_TEST(tree.topology_builds() == 2);  // rebuilt
  check("rebuilt");
  int calls = 0;
  tree.update(boxes.data(), 1);
  tree.for_each_overlapping_pair([&](int, int) { ++calls; });
  tree.update(boxes.data(), 0);
  tree.for_each_overlapping_pair([&](int, int) { ++calls; });
  BOOST_TEST(calls == 0);
}

BOOST_AUTO_TEST_SUITE_END()

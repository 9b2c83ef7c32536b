// Continuity of the contact energy (contact/README.md §1): the closest-point distances with the
// inclusion-exclusion weights make the energy a continuous (C^1) function of the positions, so a
// node sliding across a shared edge or over a vertex sees no jump, and on a flat sheet the energy
// is exactly 0.5 k_p (h* - d)^2 wherever the node is. The force is minus the gradient of that
// energy everywhere, including where the closest point changes from a triangle's interior to an
// edge or a corner, and for edge-edge terms inside their mollifier's fade zones.
#include "contact/contact_model.hpp"
#include "contact_test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using contact::ContactModel;
using contact::ContactParams;
using contact_test::elastic;
using geometry::Mesh;
using geometry::Vec3;

namespace {

// A structured n x n sheet of side 1 in z = 0, the half x > 0.5 turned about the line x = 0.5 by
// `angle` (> 0: a ridge, the far half goes down; < 0: a valley), plus one free node (the last).
Mesh folded_sheet_and_node(int n, double angle) {
  Mesh m = geometry::make_structured_rectangle(1, 1, n, n);
  for (auto& p : m.positions)
    if (p.x() > 0.5) {
      const double u = p.x() - 0.5;
      p = Vec3(0.5 + u * std::cos(angle), p.y(), -u * std::sin(angle));
    }
  m.positions.push_back(Vec3(0, 0, 1));
  return m;
}

struct Eval {
  double energy = 0;
  std::vector<double> f;
};

Eval evaluate(ContactModel& model, const std::vector<double>& x) {
  Eval e;
  e.f.assign(x.size(), 0.0);
  model.add_forces(x.data(), nullptr, e.f.data());
  e.energy = model.stats().penalty_energy;
  return e;
}

// max |f - f_fd| / max |f| by central differences over every coordinate
double gradient_error(ContactModel& model, std::vector<double> x, double eps) {
  const Eval e0 = evaluate(model, x);
  double err = 0, fmax = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double x0 = x[i];
    x[i] = x0 + eps;
    const double ep = evaluate(model, x).energy;
    x[i] = x0 - eps;
    const double em = evaluate(model, x).energy;
    x[i] = x0;
    err = std::max(err, std::abs(-(ep - em) / (2 * eps) - e0.f[i]));
    fmax = std::max(fmax, std::abs(e0.f[i]));
  }
  return fmax > 0 ? err / fmax : 0.0;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(contact_continuity)

BOOST_AUTO_TEST_CASE(flat_sheet_energy_is_exactly_the_plane_distance_penalty_everywhere) {
  // h* = 0.1 < the smallest in-plane distance between a node and a triangle not containing it
  // (0.25 / sqrt 2), so the sheet does not touch itself. The node slides at height d along lines
  // that cross edges, pass over vertices (the diagonal) and run along an edge.
  const double h = 0.1, k = 2e3, d = 0.04;
  Mesh m = folded_sheet_and_node(4, 0.0);
  ContactModel model(m, elastic(h, k));
  std::vector<double> x = contact_test::flat(m.positions);
  const int a = m.num_nodes() - 1;
  const double u_exact = 0.5 * k * (h - d) * (h - d);
  struct Path {
    Vec3 from, to;
  } paths[] = {{Vec3(0.3, 0.3, d), Vec3(0.7, 0.55, d)},
               {Vec3(0.2, 0.2, d), Vec3(0.8, 0.8, d)},   // over the vertices (0.25,0.25), (0.5,0.5), ...
               {Vec3(0.5, 0.1, d), Vec3(0.5, 0.9, d)},   // along the edge x = 0.5
               {Vec3(0.26, 0.74, -d), Vec3(0.74, 0.26, -d)}};  // below the sheet, across the other diagonal
  double max_err = 0, max_tangential = 0;
  int terms_seen = 0;
  for (const Path& p : paths) {
    for (int s = 0; s <= 400; ++s) {
      const Vec3 q = p.from + (p.to - p.from) * (s / 400.0);
      for (int c = 0; c < 3; ++c) x[3 * a + c] = q[c];
      const Eval e = evaluate(model, x);
      max_err = std::max(max_err, std::abs(e.energy - u_exact) / u_exact);
      const double fz = e.f[3 * a + 2];
      max_err = std::max(max_err, std::abs(std::abs(fz) - k * (h - d)) / (k * (h - d)));
      max_tangential = std::max(max_tangential, std::hypot(e.f[3 * a], e.f[3 * a + 1]) / (k * (h - d)));
      terms_seen = std::max(terms_seen, model.stats().active_pairs());
    }
  }
  std::printf("[contact] flat sheet: |U - k(h-d)^2/2| / U <= %.1e, tangential / normal force <= %.1e "
              "(up to %d terms at once)\n",
              max_err, max_tangential, terms_seen);
  BOOST_TEST(terms_seen >= 7);  // over a vertex: 6 triangles + 6 edges - ... (inclusion-exclusion)
  BOOST_TEST(max_err <= 1e-12);
  BOOST_TEST(max_tangential <= 1e-12);
}

BOOST_AUTO_TEST_CASE(energy_is_continuous_and_its_force_integrates_to_it_across_folds) {
  // The node slides across the fold line of a ridge (convex, 40 deg) and of a valley (concave,
  // -40 deg) at several heights, and across a shared edge next to the fold. Along every path the
  // energy change between two samples equals minus the work of the force (trapezoid rule): no
  // jump anywhere (a switching term would show a jump of up to k (h - d)^2 / 2).
  const double h = 0.1, k = 2e3;
  for (double angle : {0.7, -0.7}) {
    Mesh m = folded_sheet_and_node(4, angle);
    ContactModel model(m, elastic(h, k));
    std::vector<double> x = contact_test::flat(m.positions);
    const int a = m.num_nodes() - 1;
    for (double z : {0.03, 0.06, -0.05}) {
      for (double y : {0.3, 0.5}) {  // y = 0.5: along a row of nodes (vertices on the path)
        // near half -> above the fold line (offset z along the bisecting normal) -> far half,
        // at normal offset z from the sheet on both halves
        const double sa = std::sin(angle), ca = std::cos(angle);
        const Vec3 from(0.3, y, z), apex(0.5 + z * std::sin(0.5 * angle), y + 0.03, z * std::cos(0.5 * angle)),
            to(0.5 + 0.2 * ca + z * sa, y + 0.07, -0.2 * sa + z * ca);
        const int steps = 2000;
        Eval prev;
        double max_jump = 0, max_mismatch = 0, u_max = 0;
        for (int s = 0; s <= steps; ++s) {
          const double r = 2.0 * s / steps;
          const Vec3 q = r <= 1 ? Vec3(from + (apex - from) * r) : Vec3(apex + (to - apex) * (r - 1));
          for (int c = 0; c < 3; ++c) x[3 * a + c] = q[c];
          const Eval e = evaluate(model, x);
          u_max = std::max(u_max, e.energy);
          if (s > 0) {
            const Vec3 dx = (s <= steps / 2 ? Vec3(apex - from) : Vec3(to - apex)) * (2.0 / steps);
            double work = 0;
            for (int c = 0; c < 3; ++c) work += 0.5 * (prev.f[3 * a + c] + e.f[3 * a + c]) * dx[c];
            max_jump = std::max(max_jump, std::abs(e.energy - prev.energy));
            max_mismatch = std::max(max_mismatch, std::abs(e.energy - prev.energy + work));
          }
          prev = e;
        }
        BOOST_TEST_CONTEXT("angle " << angle << " z " << z << " y " << y) {
          BOOST_TEST(u_max > 0.0);
          // step |dx| ~ 2e-4 m: changes of order |F| |dx| ~ k (h - d) 2e-4 (~ 4e-3 U), the
          // mismatch is second order (a jump would be of order U)
          BOOST_TEST(max_jump <= 1e-2 * u_max);
          BOOST_TEST(max_mismatch <= 1e-5 * u_max);
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(force_is_minus_gradient_across_triangle_borders_and_in_fade_zones) {
  const double h = 0.1, k = 2e3, eps = 1e-8;
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  // node near the fold line, a shared edge or a vertex of ridge and valley (every coordinate of
  // every node differentiated); the positions are jittered so that the sheet nodes move too
  double worst = 0;
  int with_corrections = 0;
  for (double angle : {0.7, -0.7, 0.0}) {
    Mesh m = folded_sheet_and_node(4, angle);
    ContactModel model(m, elastic(h, k));
    const int a = m.num_nodes() - 1;
    for (int trial = 0; trial < 12; ++trial) {
      std::vector<double> x = contact_test::flat(m.positions);
      for (int i = 0; i < a; ++i)
        for (int c = 0; c < 3; ++c) x[3 * i + c] += 0.01 * u(gen);
      const Vec3 near[] = {Vec3(0.5, 0.5, 0), Vec3(0.5, 0.375, 0), Vec3(0.25, 0.5, 0), Vec3(0.375, 0.375, 0)};
      const Vec3 q = near[trial % 4] + Vec3(0.04 * u(gen), 0.04 * u(gen), 0.05 + 0.03 * u(gen));
      for (int c = 0; c < 3; ++c) x[3 * a + c] = q[c];
      evaluate(model, x);
      if (model.stats().active_pairs() == 0) continue;
      if (model.stats().point_edge_pairs + model.stats().point_point_pairs > 0) ++with_corrections;
      worst = std::max(worst, gradient_error(model, x, eps));
    }
  }
  // edge-edge terms with the closest point in the end fade zone (s ~ 0.05) and with nearly
  // parallel edges (sin^2 angle ~ 0.5e-2, inside the parallel fade); each edge in a triangle
  // whose third corner is far away
  double worst_ee = 0, sum_f = 0, torque = 0, mollifier_min = 1;
  for (int trial = 0; trial < 8; ++trial) {
    Mesh m;
    const double s_end = trial < 4 ? 0.05 + 0.01 * trial : 0.5;
    const double angle = trial < 4 ? 0.8 : std::asin(std::sqrt(0.002 + 0.002 * (trial - 4)));
    const Vec3 c(-1 + 2 * s_end, 0, 0.04);  // crossing point over edge P
    const Vec3 dir(std::cos(angle), std::sin(angle), 0);
    m.positions = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, -5), c - 0.6 * dir, c + 0.9 * dir, c + Vec3(0, 0, 5)};
    m.triangles = {{0, 1, 2}, {3, 4, 5}};
    std::vector<double> x = contact_test::flat(m.positions);
    for (double& q : x) q += 1e-3 * u(gen);
    ContactModel model(m, elastic(h, k));
    const Eval e = evaluate(model, x);
    BOOST_TEST_CONTEXT("edge-edge trial " << trial) {
      BOOST_TEST(model.stats().edge_edge_pairs == 1);
      if (model.stats().edge_edge_pairs != 1) continue;
      const double M = model.active_pairs().back().weight;
      mollifier_min = std::min(mollifier_min, M);
      BOOST_TEST(M < 1.0);  // inside a fade zone
      worst_ee = std::max(worst_ee, gradient_error(model, x, eps));
      Vec3 fs = Vec3::Zero(), tq = Vec3::Zero();
      double fmax = 0, tscale = 0;
      for (int i = 0; i < m.num_nodes(); ++i) {
        const Vec3 fi(e.f[3 * i], e.f[3 * i + 1], e.f[3 * i + 2]), xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        fs += fi, tq += xi.cross(fi);
        fmax = std::max(fmax, fi.norm()), tscale = std::max(tscale, xi.norm() * fi.norm());
      }
      sum_f = std::max(sum_f, fs.norm() / fmax);
      torque = std::max(torque, tq.norm() / tscale);
    }
  }
  std::printf("[contact] gradient check across borders: max|f - f_fd|/max|f| = %.1e (%d configurations "
              "with edge/vertex corrections); edge-edge in fade zones (M >= %.2f): %.1e, |sum f| %.1e, "
              "|torque| %.1e (relative)\n",
              worst, with_corrections, mollifier_min, worst_ee, sum_f, torque);
  BOOST_TEST(with_corrections >= 5);
  BOOST_TEST(worst <= 1e-6);
  BOOST_TEST(worst_ee <= 1e-6);
  BOOST_TEST(sum_f <= 1e-12);
  BOOST_TEST(torque <= 1e-12);
}

BOOST_AUTO_TEST_CASE(crease_weight_of_edge_edge_terms_is_differentiated_exactly) {
  // Two gently bent sheets (dihedral angles ~2-10 deg, inside the crease fade 0 < omega < 1)
  // crossing at 30 deg, 0.6 h* apart: edge-edge terms with weight W in (0, 1), whose gradient
  // reaches the opposite corners of the edges' triangles.
  const double l = 0.1, h = 0.3 * l, k = 3e3;
  Mesh a = geometry::make_structured_rectangle(0.6, 0.6, 6, 6), b = a;
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& p : a.positions) p.z() = 0.006 * u(gen);
  for (auto& p : b.positions) {
    const double c = std::cos(0.5), s = std::sin(0.5);
    p = Vec3(c * (p.x() - 0.3) - s * (p.y() - 0.3) + 0.3, s * (p.x() - 0.3) + c * (p.y() - 0.3) + 0.3, 0.6 * h + 0.006 * u(gen));
  }
  const Mesh m = contact_test::merge(a, b);
  ContactModel model(m, elastic(h, k));
  const std::vector<double> x = contact_test::flat(m.positions);
  evaluate(model, x);
  int partial = 0;
  for (const auto& t : model.active_pairs())
    if (t.kind == contact::PairKind::edge_edge && t.weight < 0.999) ++partial;
  const double err = gradient_error(model, x, 1e-8);
  ContactParams all = elastic(h, k);
  all.crease_angle = 0;  // every edge a crease: the previous behaviour, more edge-edge terms
  ContactModel every(m, all);
  evaluate(every, x);
  std::printf("[contact] bent sheets: %d edge-edge terms (%d with crease weight < 1; %d with crease_angle 0), "
              "max|f - f_fd|/max|f| = %.1e\n",
              model.stats().edge_edge_pairs, partial, every.stats().edge_edge_pairs, err);
  BOOST_TEST(partial >= 5);
  BOOST_TEST(every.stats().penalty_energy > model.stats().penalty_energy);  // weights W < 1 there
  BOOST_TEST(err <= 1e-6);
}

BOOST_AUTO_TEST_CASE(edge_edge_term_vanishes_continuously_at_the_edge_ends) {
  // Edge R slides along edge P until their crossing passes P's end: the edge-edge energy goes
  // to zero continuously (the old interior test switched it off at full overlap).
  const double h = 0.1, k = 4e3, d = 0.03;
  const Mesh m = contact_test::crossing_edges(0.0, d);
  ContactModel model(m, elastic(h, k));
  std::vector<double> x = contact_test::flat(m.positions);
  double prev = -1, max_jump = 0, ee_near_end = 1, ee_full = 0;
  const int steps = 1000;
  const double u = 0.5 * k * (h - d) * (h - d);
  for (int s = 0; s <= steps; ++s) {
    const double cx = 0.5 + 0.6 * s / steps;  // crossing from s = 0.75 to beyond the end (1.1)
    for (int i : {3, 4, 5}) x[3 * i] = cx;
    const double e = evaluate(model, x).energy;
    double ee = 0;  // the edge-edge term's energy M U
    for (const auto& t : model.active_pairs())
      if (t.kind == contact::PairKind::edge_edge) ee += t.weight * 0.5 * k * (h - t.distance) * (h - t.distance);
    if (s == 0) ee_full = ee;
    if (cx > 0.999 && cx < 1.0) ee_near_end = std::min(ee_near_end, ee);
    // near and beyond the end, P's endpoint (node 1) takes over: point-triangle with R's triangle
    if (prev >= 0) max_jump = std::max(max_jump, std::abs(e - prev));
    prev = e;
  }
  BOOST_TEST(ee_full == u, boost::test_tools::tolerance(1e-12));  // s = 0.75: outside the fade zone
  BOOST_TEST(ee_near_end <= 1e-4 * u);
  BOOST_TEST(max_jump <= 0.02 * u);  // 1000 steps, the fade zone (width 0.1 of the edge) has 100
}

BOOST_AUTO_TEST_SUITE_END()

// The continuous-collision velocity filter (contact/README.md §7): after it, no candidate pair
// comes closer than its floor (contact::filter_floor: half the separation h*, or d_n/2 inside that) anywhere on the step, checked here on a
// dense sampling of the step against brute-force distances of every non-adjacent pair; the
// impulses keep linear and angular momentum and remove kinetic energy; the energy book of
// central differences stays an identity with the filter on.

#include "contact/contact_model.hpp"
#include "contact_test_support.hpp"
#include "geometry/proximity.hpp"
#include "geometry/shapes.hpp"
#include "mechanics/central_difference.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using contact::ContactModel;
using contact::ContactParams;
using geometry::Mesh;
using geometry::Vec3;

namespace {

// Distance of node a to triangle t, and of two edges (brute force, closed primitives).
double pt_distance(const double* x, int a, const std::array<int, 3>& t) {
  contact::PointTriangleProximity p;
  if (contact::point_triangle_proximity(x + 3 * a, x + 3 * t[0], x + 3 * t[1], x + 3 * t[2],
                                        std::numeric_limits<double>::infinity(), p))
    return p.distance;
  return std::numeric_limits<double>::infinity();
}

// The smallest distance over every node-triangle and edge-edge pair sharing no node, relative to
// each pair's floor (contact::filter_floor), over 201 samples of the step x + tau dt v: >= 1 means clear.
double worst_floor_ratio(const Mesh& m, const ContactModel& model, const std::vector<double>& x,
                         const std::vector<double>& v, double dt, double xi) {
  const auto& edges = model.edges();
  double worst = std::numeric_limits<double>::infinity();
  std::vector<double> y(x.size());
  std::vector<double> d0_pt, d0_ee;
  for (int k = 0; k <= 200; ++k) {
    const double tau = k / 200.0;
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + tau * dt * v[i];
    std::size_t ipt = 0, iee = 0;
    for (int a = 0; a < m.num_nodes(); ++a)
      for (const auto& t : m.triangles) {
        if (t[0] == a || t[1] == a || t[2] == a) continue;
        const double d = pt_distance(y.data(), a, t);
        if (k == 0) d0_pt.push_back(d);
        const double d0 = d0_pt[ipt++], floor = contact::filter_floor(d0, xi);
        worst = std::min(worst, d / floor);
      }
    for (std::size_t e = 0; e < edges.size(); ++e)
      for (std::size_t g = e + 1; g < edges.size(); ++g) {
        const auto& p = edges[e];
        const auto& q = edges[g];
        if (p[0] == q[0] || p[0] == q[1] || p[1] == q[0] || p[1] == q[1]) continue;
        const double d = contact::segment_segment_distance(y.data() + 3 * p[0], y.data() + 3 * p[1],
                                                           y.data() + 3 * q[0], y.data() + 3 * q[1]);
        if (k == 0) d0_ee.push_back(d);
        const double d0 = d0_ee[iee++], floor = contact::filter_floor(d0, xi);
        worst = std::min(worst, d / floor);
      }
  }
  return worst;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(velocity_filter)

// A free node flying at a free triangle 50 h* per step: without the filter it passes through.
BOOST_AUTO_TEST_CASE(a_node_that_would_tunnel_is_stopped_short_with_momentum_kept) {
  Mesh mesh;
  mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.2, 0.3, 0.01)};
  mesh.triangles = {{0, 1, 2}};
  const double h = 0.02, dt = 1e-3;
  ContactParams p;
  p.thickness = h;
  p.stiffness = 0;  // the filter alone
  p.separation = 0.1;
  ContactModel model(mesh, p);
  const std::vector<double> mass = {1.0, 2.0, 3.0, 0.5};
  model.set_masses(mass);
  std::vector<double> x = contact_test::flat(mesh.positions), f(12, 0.0);
  std::vector<double> v = {0.1, 0, 0, 0, 0.2, 0, 0, 0, 0, 3.0, -1.0, -1000.0};  // node 3: 1 m per step down
  const std::vector<double> v0 = v;
  model.add_forces(x.data(), v.data(), f.data());
  const contact::FilterStats& s = model.filter_velocities(x.data(), v.data(), dt);
  BOOST_TEST(s.flagged_pairs >= 1);
  BOOST_TEST(s.frozen_nodes == 0);
  BOOST_TEST(s.kinetic_change < 0);
  BOOST_TEST(worst_floor_ratio(mesh, model, x, v, dt, 0.1 * h) >= 1.0);
  // linear and angular momentum about the origin are those before the filter
  Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero(), l0 = Vec3::Zero(), l1 = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    const Vec3 a(v0[3 * i], v0[3 * i + 1], v0[3 * i + 2]), b(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    p0 += mass[i] * a, p1 += mass[i] * b, l0 += mass[i] * xi.cross(a), l1 += mass[i] * xi.cross(b);
  }
  BOOST_TEST((p1 - p0).norm() < 1e-12 * p0.norm());
  BOOST_TEST((l1 - l0).norm() < 1e-12 * (l0.norm() + 1.0));
  // at the end the node is still on its side of the (moving) triangle's plane
  std::vector<double> end(12);
  for (int i = 0; i < 12; ++i) end[i] = x[i] + dt * v[i];
  const Vec3 a(end[0], end[1], end[2]), b(end[3], end[4], end[5]), c(end[6], end[7], end[8]), q(end[9], end[10], end[11]);
  BOOST_TEST((q - a).dot((b - a).cross(c - a)) > 0.0);
}

// Random fast motions of two overlapping sheets (rms 2 h* per step, some pairs crossing):
// every pair of the brute-force set stays at or above its floor over the whole step, and the
// sheets do not intersect at the end (CGAL).
BOOST_AUTO_TEST_CASE(random_fast_motion_of_two_sheets_keeps_every_pair_above_its_floor) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const double h = 0.02, l = 0.05, dt = 1e-3;
    Mesh mesh = contact_test::two_overlapping_sheets(4, l, 2 * h, seed);  // layers ~h apart
    for (int skin : {0, 1}) {
      ContactParams p;
      p.thickness = h;
      p.stiffness = 0;
      p.separation = 0.1;
      p.skin = skin * 0.5 * h;
      ContactModel model(mesh, p);
      std::vector<double> mass(mesh.num_nodes());
      std::mt19937 gen(seed);
      std::uniform_real_distribution<double> u(-1, 1);
      for (double& m : mass) m = 1 + 0.5 * u(gen);
      model.set_masses(mass);
      std::vector<double> x = contact_test::flat(mesh.positions), f(x.size(), 0.0), v(x.size());
      for (double& c : v) c = 2 * h / dt * u(gen);
      model.add_forces(x.data(), v.data(), f.data());
      const contact::FilterStats& s = model.filter_velocities(x.data(), v.data(), dt);
      BOOST_TEST_CONTEXT("seed " << seed << ", skin " << skin) {
        BOOST_TEST(s.flagged_pairs > 0);
        BOOST_TEST(worst_floor_ratio(mesh, model, x, v, dt, 0.1 * h) >= 1.0);
        std::vector<Vec3> end(mesh.num_nodes());
        for (int i = 0; i < mesh.num_nodes(); ++i) end[i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) + dt * Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        std::vector<double> ef = contact_test::flat(end);
        BOOST_TEST(geometry::find_self_intersections(mesh, ef.data(), 10).pairs.empty());
      }
    }
  }
}

// A stack of three sheets, the outer two driven at each other at 10 h* per step through a middle
// one at rest: a pair's impulse undoes its neighbour's, the Gauss-Seidel passes cannot settle the
// sandwich, and the rigid impact zones must (Bridson, Fedkiw & Anderson 2002, §7.4): every pair
// stays above its floor on the whole step, the linear momentum is kept to round-off and the
// angular momentum to O(omega dt), and no node is stopped.
BOOST_AUTO_TEST_CASE(a_crushed_stack_is_settled_by_rigid_impact_zones_with_momentum_kept) {
  const double h = 0.02, l = 0.05, dt = 1e-3;
  const int n = 4;
  Mesh bottom = geometry::make_structured_rectangle(n * l, n * l, n, n), middle = bottom, top = bottom;
  const Eigen::AngleAxisd rot(0.4, Vec3::UnitZ());
  const Vec3 centre(0.5 * n * l, 0.5 * n * l, 0);
  for (auto& p : middle.positions) p = rot * (p - centre) + centre + Vec3(0.013, 0.007, 0.5 * h);
  for (auto& p : top.positions) p = rot.inverse() * (p - centre) + centre + Vec3(-0.011, 0.017, h);
  const Mesh mesh = contact_test::merge(contact_test::merge(bottom, middle), top);
  ContactParams p;
  p.thickness = h;
  p.stiffness = 0;
  p.separation = 0.1;
  ContactModel model(mesh, p);
  std::vector<double> mass(mesh.num_nodes(), 1.0);
  model.set_masses(mass);
  std::vector<double> x = contact_test::flat(mesh.positions), f(x.size(), 0.0), v(x.size(), 0.0);
  const int nb = bottom.num_nodes(), nm = middle.num_nodes();
  for (int i = 0; i < mesh.num_nodes(); ++i) v[3 * i + 2] = i < nb ? 10 * h / dt : i >= nb + nm ? -10 * h / dt : 0.0;
  const std::vector<double> v0 = v;
  model.add_forces(x.data(), v.data(), f.data());
  const contact::FilterStats& s = model.filter_velocities(x.data(), v.data(), dt);
  BOOST_TEST(s.flagged_pairs > 0);
  BOOST_TEST(s.impact_zones >= 1);
  BOOST_TEST(s.frozen_nodes == 0);
  BOOST_TEST(worst_floor_ratio(mesh, model, x, v, dt, 0.1 * h) >= 1.0);
  Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero(), l0 = Vec3::Zero(), l1 = Vec3::Zero();
  double l_scale = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]) ;
    const Vec3 a(v0[3 * i], v0[3 * i + 1], v0[3 * i + 2]), b(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    p0 += mass[i] * a, p1 += mass[i] * b, l0 += mass[i] * xi.cross(a), l1 += mass[i] * xi.cross(b);
    l_scale += mass[i] * xi.norm() * a.norm();
  }
  BOOST_TEST((p1 - p0).norm() < 1e-12 * 3 * h / dt * mesh.num_nodes());
  BOOST_TEST_MESSAGE("zones " << s.impact_zones << ", zone nodes " << s.zone_nodes << ", rounds " << s.zone_rounds
                              << ", angular momentum change / scale " << (l1 - l0).norm() / l_scale);
  // The chord of each zone's rotation: O(omega dt), large in this violent step (1.8 %).
  BOOST_TEST((l1 - l0).norm() < 5e-2 * l_scale);
}

// Central differences with the filter: the filter's velocity change is booked as an extra force,
// so the energy balance of a damped point driven into a fixed triangle stays an identity.
BOOST_AUTO_TEST_CASE(the_energy_book_stays_an_identity_with_the_filter) {
  Mesh mesh;
  mesh.positions = {Vec3(-1, -1, 0), Vec3(2, -1, 0), Vec3(-1, 2, 0), Vec3(0.1, 0.2, 0.05)};
  mesh.triangles = {{0, 1, 2}};
  const double inf = std::numeric_limits<double>::infinity(), dt = 1e-3;
  ContactParams p;
  p.thickness = 0.01;
  p.stiffness = 0;
  p.separation = 0.1;
  ContactModel model(mesh, p);
  model.set_masses({inf, inf, inf, 0.5});
  mechanics::CentralDifference cd({1, 1, 1, 0.5}, contact_test::flat(mesh.positions), dt, 2.0);
  for (int node = 0; node < 3; ++node)
    for (int c = 0; c < 3; ++c) cd.fix_dof(node, c);
  long acting = 0;
  cd.set_velocity_filter([&](const double* x, double* v, double step) {
    acting += model.filter_velocities(x, v, step).flagged_pairs > 0;
  });
  double min_z = inf;
  for (int k = 0; k < 400; ++k) {
    std::fill(cd.f_ext().begin(), cd.f_ext().end(), 0.0);
    std::fill(cd.f_extra().begin(), cd.f_extra().end(), 0.0);
    cd.f_ext()[11] = -0.5 * 200;  // 200 m/s^2 down
    model.add_forces(cd.positions().data(), cd.latest_velocity().data(), cd.f_extra().data());
    cd.update_velocities(true);
    cd.update_positions();
    min_z = std::min(min_z, cd.positions()[11]);
  }
  const auto& e = cd.energy();
  BOOST_TEST(acting > 0);
  BOOST_TEST(min_z > 0.0);
  BOOST_TEST(e.contact_work < 0.0);  // the filter's impulses remove energy
  BOOST_TEST(std::abs(e.balance_error()) < 1e-12 * e.external_work);
}

BOOST_AUTO_TEST_SUITE_END()

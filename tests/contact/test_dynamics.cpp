// A node dropped on a fixed triangle, integrated by the test's own explicit central differences
// in velocity form (as springmass::Simulation): rebounds with penetration v sqrt(m/k_p) < 10 %
// of h*, conserves kinetic + gravity + penalty energy (within 1 % when the contact is resolved
// by ~20 steps), and with damping comes to rest at separation h* - m g / k_p (contact/README.md §4).
#include "contact/contact_model.hpp"
#include "contact_test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <vector>

using contact::ContactModel;
using contact::ContactParams;
using geometry::Mesh;
using geometry::Vec3;

namespace {

struct DropResult {
  double max_penetration = 0;       // max (h* - |d|)/h* [-]
  double impact_speed = 0;          // [m/s]
  double max_rel_energy_gain_free = 0;  // max E/E0 - 1 over free-flight steps after the first impact [-]
  double max_rel_energy_loss_free = 0;  // max 1 - E/E0 over the same steps [-]
  double max_rel_energy_dev_contact = 0;  // |E/E0 - 1| over steps in contact [-]
  int bounces = 0;
  double final_z = 0, final_speed = 0;
};

// Node 3 (mass m) starts at rest at height z0 above the interior of a large fixed triangle
// (infinite masses) in z = 0; gravity g along -z.
DropResult drop(double m, double dt, double h, double z0, double zeta, double t_end, double k_fraction) {
  const double g = 9.81;
  Mesh mesh;
  mesh.positions = {Vec3(-1, -1, 0), Vec3(2, -1, 0), Vec3(-1, 2, 0), Vec3(0.1, 0.2, z0)};
  mesh.triangles = {{0, 1, 2}};
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> mass = {inf, inf, inf, m};
  ContactParams p;
  p.thickness = h;
  p.stiffness = k_fraction * contact::stable_stiffness(mass, dt);  // k_fraction * 0.25 m / dt^2
  p.damping_ratio = zeta;
  ContactModel model(mesh, p);
  model.set_masses(mass);
  std::vector<double> x = contact_test::flat(mesh.positions), v_half(12, 0.0), f(12);
  auto force = [&](const double* v) {
    std::fill(f.begin(), f.end(), 0.0);
    model.add_forces(x.data(), v, f.data());
    return f[11] - m * g;  // z force on the free node; it only moves along z
  };
  // start (Eq 12 analogue): v_{-1/2} = -dt/2 F_0/m
  double fz = force(v_half.data());
  v_half[11] = -0.5 * dt * fz / m;
  DropResult r;
  double e0 = m * g * z0;
  bool touched = false, in_contact_prev = false;
  const long steps = static_cast<long>(t_end / dt);
  for (long n = 0; n < steps; ++n) {
    fz = force(v_half.data());  // damping sees v_{n-1/2}
    const bool in_contact = model.stats().point_triangle_pairs > 0;
    const double v_old = v_half[11];
    const double v_new = v_old + dt * fz / m;
    const double vn = 0.5 * (v_old + v_new);
    const double e = 0.5 * m * vn * vn + m * g * x[11] + model.stats().penalty_energy;
    if (in_contact) {
      if (!touched) r.impact_speed = std::abs(vn);
      touched = true;
      r.max_penetration = std::max(r.max_penetration, model.stats().max_penetration);
      r.max_rel_energy_dev_contact = std::max(r.max_rel_energy_dev_contact, std::abs(e / e0 - 1));
    } else if (touched) {
      r.max_rel_energy_gain_free = std::max(r.max_rel_energy_gain_free, e / e0 - 1);
      r.max_rel_energy_loss_free = std::max(r.max_rel_energy_loss_free, 1 - e / e0);
    }
    if (in_contact && !in_contact_prev) ++r.bounces;
    in_contact_prev = in_contact;
    v_half[11] = v_new;
    x[11] += dt * v_new;
  }
  r.final_z = x[11];
  r.final_speed = std::abs(v_half[11]);
  return r;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(contact_dynamics)

// At the stability bound (omega dt = 0.5) the bounce is stable and the penetration is the
// predicted 2 v dt; the energy is only bounded: each impact changes it by a few per cent
// (the sign depends on the phase of the contact onset within a step).
BOOST_AUTO_TEST_CASE(undamped_drop_at_the_stability_bound) {
  const double m = 1e-3, dt = 1e-4, h = 1e-3, g = 9.81;
  const double v_impact = 0.4;                          // h* = 25 v dt
  const double z0 = h + v_impact * v_impact / (2 * g);  // contact starts at z = h*
  const DropResult r = drop(m, dt, h, z0, 0.0, 1.0, 1.0);
  const double k = 0.25 * m / (dt * dt);
  const double predicted = contact::impact_penetration(v_impact, m, k) / h;  // 2 v dt / h* = 0.08
  std::printf("[contact] undamped drop, k_p = 0.25 m/dt^2: %d bounces, impact %.3f m/s, max penetration %.4f h* "
              "(predicted %.4f), max energy gain / loss in free flight %.2e / %.2e, max |E/E0 - 1| in contact %.2e\n",
              r.bounces, r.impact_speed, r.max_penetration, predicted, r.max_rel_energy_gain_free, r.max_rel_energy_loss_free,
              r.max_rel_energy_dev_contact);
  BOOST_TEST(r.bounces >= 5);
  BOOST_TEST(r.max_penetration < 0.10);
  BOOST_TEST(r.max_penetration == predicted, boost::test_tools::tolerance(0.15));
  BOOST_TEST(r.max_rel_energy_gain_free <= 0.10);    // bounded (stable), not accurate
  BOOST_TEST(r.max_rel_energy_dev_contact <= 0.20);
}

// At 0.1 x the stability bound (omega dt = 0.16, ~20 steps per contact) the undamped bounce
// conserves kinetic + gravity + penalty energy within 1 %; h* = 83 v dt keeps the penetration
// 2 v dt / sqrt(0.1) below 10 % of h*.
BOOST_AUTO_TEST_CASE(undamped_drop_conserves_energy_at_a_tenth_of_the_bound) {
  const double m = 1e-3, dt = 1e-4, h = 1e-3, g = 9.81;
  const double v_impact = 0.12;
  const double z0 = h + v_impact * v_impact / (2 * g);
  const DropResult r = drop(m, dt, h, z0, 0.0, 1.0, 0.1);
  const double k = 0.1 * 0.25 * m / (dt * dt);
  const double predicted = contact::impact_penetration(v_impact, m, k) / h;
  std::printf("[contact] undamped drop, k_p = 0.025 m/dt^2: %d bounces, impact %.3f m/s, max penetration %.4f h* "
              "(predicted %.4f), max energy gain / loss in free flight %.2e / %.2e, max |E/E0 - 1| in contact %.2e\n",
              r.bounces, r.impact_speed, r.max_penetration, predicted, r.max_rel_energy_gain_free, r.max_rel_energy_loss_free,
              r.max_rel_energy_dev_contact);
  BOOST_TEST(r.bounces >= 10);
  BOOST_TEST(r.max_penetration < 0.10);
  BOOST_TEST(r.max_penetration == predicted, boost::test_tools::tolerance(0.15));
  BOOST_TEST(r.max_rel_energy_gain_free <= 0.01);
  BOOST_TEST(r.max_rel_energy_dev_contact <= 0.02);
}

BOOST_AUTO_TEST_CASE(damped_drop_comes_to_rest_at_separation_h) {
  const double m = 1e-3, dt = 1e-4, h = 1e-3, g = 9.81;
  const double z0 = h + 0.4 * 0.4 / (2 * g);
  const DropResult r = drop(m, dt, h, z0, 1.0, 1.0, 1.0);
  const double k = 0.25 * m / (dt * dt);
  const double rest = h - m * g / k;
  std::printf("[contact] damped drop (zeta 1, k_p = 0.25 m/dt^2): %d contact episode(s), max penetration %.4f h*, "
              "final z = %.7e m (h* - mg/k_p = %.7e), final speed %.1e m/s\n",
              r.bounces, r.max_penetration, r.final_z, rest, r.final_speed);
  BOOST_TEST(r.max_penetration < 0.10);
  BOOST_TEST(std::abs(r.final_z - rest) <= 1e-3 * h);
  BOOST_TEST(r.final_speed <= 1e-6);
}

BOOST_AUTO_TEST_SUITE_END()

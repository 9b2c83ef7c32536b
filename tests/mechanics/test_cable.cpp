// Cables (mechanics/cable.hpp, papers/cables.md): the tension-only bar's force against the
// gradient of its energy (Eq C1-C3), no force when slack, no net force or moment, the lumped
// mass (Eq C4), the stable bound (Eq C5) measured on the integrator, and the energy book with
// the cable energy as strain energy.

#include "mechanics/cable.hpp"
#include "mechanics/central_difference.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

mechanics::CableSegment segment(int a, int b, double rest, const mechanics::CableMaterial& m = {}) {
  mechanics::CableSegment s;
  s.a = a, s.b = b, s.rest_length = rest;
  s.axial_stiffness = m.axial_stiffness();
  s.mass_per_length = m.mass_per_length();
  s.wave_speed = m.wave_speed();
  return s;
}

// A chain of n segments over 4 random nodes (a small net: node 3 joins three cables), the rest
// lengths a fraction `rest_fraction` of the random configuration's lengths.
struct Net {
  mechanics::CableNetwork net;
  std::vector<double> x;
  Net(double rest_fraction, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    x.resize(12);
    for (double& c : x) c = u(rng);
    const int pairs[4][2] = {{0, 3}, {1, 3}, {2, 3}, {0, 1}};
    for (auto& p : pairs) {
      double l2 = 0;
      for (int c = 0; c < 3; ++c) l2 += std::pow(x[3 * p[1] + c] - x[3 * p[0] + c], 2);
      net.add_segment(segment(p[0], p[1], rest_fraction * std::sqrt(l2)));
    }
  }
};

}  // namespace

BOOST_AUTO_TEST_SUITE(cable)

BOOST_AUTO_TEST_CASE(kevlar_defaults) {
  const mechanics::CableMaterial m;
  BOOST_TEST(m.area() == M_PI * 0.36e-6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.axial_stiffness() == 1.31e11 * M_PI * 0.36e-6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.wave_speed() == std::sqrt(1.31e11 / 1440), boost::test_tools::tolerance(1e-12));
  mechanics::CableMaterial bad = m;
  bad.diameter = 0;
  BOOST_CHECK_THROW(mechanics::validate(bad), std::invalid_argument);
}

// Eq C1 at one stretch, C2 at the same, zero in compression.
BOOST_AUTO_TEST_CASE(tension_law) {
  const mechanics::CableSegment s = segment(0, 1, 2.0);
  BOOST_TEST(mechanics::segment_tension(s, 2.002) == s.axial_stiffness * 1e-3, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(mechanics::segment_energy(s, 2.002) == 0.5 * s.axial_stiffness * 4e-6 / 2.0, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(mechanics::segment_tension(s, 2.0) == 0.0);
  BOOST_TEST(mechanics::segment_tension(s, 1.5) == 0.0);
  BOOST_TEST(mechanics::segment_energy(s, 1.5) == 0.0);
}

// Eq C3: f = -dW/dx by central differences (every dof of a taut net), to the O(h^2) of the
// difference: relative 1e-7 at h = 1e-6 x the size.
BOOST_AUTO_TEST_CASE(force_is_minus_energy_gradient) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Net n(0.9, seed);  // every segment stretched by 1/0.9
    std::vector<double> f(12, 0.0);
    n.net.add_forces(n.x.data(), f.data());
    double fmax = 0;
    for (double v : f) fmax = std::max(fmax, std::abs(v));
    const double h = 1e-6;
    for (int i = 0; i < 12; ++i) {
      std::vector<double> xp = n.x, xm = n.x;
      xp[i] += h, xm[i] -= h;
      const double grad = (n.net.strain_energy(xp.data()) - n.net.strain_energy(xm.data())) / (2 * h);
      BOOST_TEST(std::abs(f[i] + grad) <= 1e-7 * fmax, "seed " << seed << " dof " << i << ": f " << f[i] << " vs -dW/dx " << -grad);
    }
    // the energy returned with the forces is the energy
    std::vector<double> g(12, 0.0);
    BOOST_TEST(n.net.add_forces(n.x.data(), g.data()) == n.net.strain_energy(n.x.data()), boost::test_tools::tolerance(1e-14));
  }
}

BOOST_AUTO_TEST_CASE(slack_cables_carry_nothing) {
  Net n(1.1, 7);  // every rest length 10 % longer than the distance: slack
  std::vector<double> f(12, 0.0);
  BOOST_TEST(n.net.add_forces(n.x.data(), f.data()) == 0.0);
  for (double v : f) BOOST_TEST(v == 0.0);
  for (double t : n.net.tensions(n.x.data())) BOOST_TEST(t == 0.0);
  // exactly at the rest length too (and a zero-length segment gives no NaN)
  mechanics::CableNetwork z;
  z.add_segment(segment(0, 1, 1.0));
  std::vector<double> x = {0, 0, 0, 0, 0, 0}, g(6, 0.0);
  z.add_forces(x.data(), g.data());
  for (double v : g) BOOST_TEST(v == 0.0);
}

// No net force, no net moment about the origin (internal forces along the segments).
BOOST_AUTO_TEST_CASE(momentum_and_angular_momentum) {
  for (unsigned seed = 11; seed <= 15; ++seed) {
    Net n(0.8, seed);
    std::vector<double> f(12, 0.0);
    n.net.add_forces(n.x.data(), f.data());
    double sum[3] = {0, 0, 0}, moment[3] = {0, 0, 0}, fmax = 0;
    for (int i = 0; i < 4; ++i) {
      const double* xi = &n.x[3 * i];
      const double* fi = &f[3 * i];
      for (int c = 0; c < 3; ++c) sum[c] += fi[c], fmax = std::max(fmax, std::abs(fi[c]));
      moment[0] += xi[1] * fi[2] - xi[2] * fi[1];
      moment[1] += xi[2] * fi[0] - xi[0] * fi[2];
      moment[2] += xi[0] * fi[1] - xi[1] * fi[0];
    }
    for (int c = 0; c < 3; ++c) {
      BOOST_TEST(std::abs(sum[c]) <= 1e-14 * fmax);
      BOOST_TEST(std::abs(moment[c]) <= 1e-14 * fmax);
    }
  }
}

// Eq C4: rho A L in total, half at each end.
BOOST_AUTO_TEST_CASE(lumped_mass) {
  const mechanics::CableMaterial m;
  mechanics::CableNetwork net;
  net.add_segment(segment(0, 1, 0.5, m));
  net.add_segment(segment(1, 2, 0.25, m));
  std::vector<double> mass(3, 0.0);
  net.add_lumped_masses(mass);
  BOOST_TEST(mass[0] == 0.25 * m.mass_per_length(), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(mass[1] == 0.375 * m.mass_per_length(), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(mass[0] + mass[1] + mass[2] == 0.75 * m.mass_per_length(), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(net.stable_time_step() == 0.25 / m.wave_speed(), boost::test_tools::tolerance(1e-12));
}

namespace {
// One Kevlar segment of rest length L from node 0 at the origin to node 1 at x = x1 on the
// x axis, each node with its lumped mass, through the shared integrator at dt = factor x C5 with
// the cable as elastic forces; a pull +-EA eps0 (body force on node 1, and on node 0 unless it
// is held) keeps it taut at the equilibrium strain eps0.
struct PulledBar {
  mechanics::CableMaterial m;
  mechanics::CableNetwork net;
  std::unique_ptr<mechanics::CentralDifference> cd;
  PulledBar(double L, double x1, double factor, double eps0, bool hold_0) {
    net.add_segment(segment(0, 1, L, m));
    std::vector<double> mass(2, 0.0);
    net.add_lumped_masses(mass);
    cd = std::make_unique<mechanics::CentralDifference>(mass, std::vector<double>{0, 0, 0, x1, 0, 0},
                                                        factor * net.stable_time_step(), 0.0);
    const double pull = m.axial_stiffness() * eps0;
    if (hold_0) cd->fix_dof(0, 0), cd->fix_dof(0, 1), cd->fix_dof(0, 2);
    cd->set_body_force({hold_0 ? 0.0 : -pull, 0, 0, pull, 0, 0});
    const mechanics::CableNetwork* c = &net;
    cd->set_elastic_forces([c](const double* x, double* f) { return c->add_forces(x, f); });
  }
  void forces_and_velocities() {
    std::fill(cd->f_int().begin(), cd->f_int().end(), 0.0);
    std::fill(cd->f_ext().begin(), cd->f_ext().end(), 0.0);
    cd->update_velocities(false);
  }
};

// A free-free bar stretched to 1.5 eps0 about its equilibrium eps0 and let go: the largest
// |strain - eps0| over `periods` of its oscillation at dt = factor x the bound.
double free_bar_max_strain(double factor, double periods) {
  const double L = 0.1, eps0 = 1e-3;
  PulledBar bar(L, L * (1 + 1.5 * eps0), factor, eps0, false);
  const double dt = bar.cd->dt();
  const long steps = std::lround(periods * M_PI * L / bar.m.wave_speed() / dt);  // period 2 pi / (2 c / L)
  double e_max = 0;
  for (long k = 0; k < steps; ++k) {
    bar.forces_and_velocities();
    const double l = bar.cd->positions()[3] - bar.cd->positions()[0];
    e_max = std::max(e_max, std::abs(l / L - 1 - eps0));
    if (!std::isfinite(l) || e_max > 1) break;
    bar.cd->update_positions();
  }
  return e_max;
}
}  // namespace

// Eq C5 is the exact limit of the lumped bar: at 0.98 x the bound the oscillation stays at its
// amplitude (0.5 eps0 about eps0), at 1.02 x it grows without bound.
BOOST_AUTO_TEST_CASE(stable_bound_is_the_bar_limit) {
  BOOST_TEST(free_bar_max_strain(0.98, 200) <= 0.5e-3 * 1.001);
  BOOST_TEST(free_bar_max_strain(1.02, 200) > 1e-2);
}

// The cable energy is strain energy of the book: an undamped pulled bar (taut, linear) keeps the
// balance to round-off, and the initial strain energy is the cable's at x_0.
BOOST_AUTO_TEST_CASE(energy_book_closes) {
  PulledBar bar(1.0, 1.002, 0.9, 1e-3, true);
  mechanics::CentralDifference& cd = *bar.cd;
  const double w0 = bar.net.strain_energy(cd.positions().data());
  BOOST_TEST(cd.energy().initial_strain == w0, boost::test_tools::tolerance(1e-14));
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    bar.forces_and_velocities();
    cd.energy().strain = cd.elastic_energy();
    worst = std::max(worst, std::abs(cd.energy().balance_error()) / w0);
    cd.update_positions();
  }
  BOOST_TEST(worst < 1e-9);
}

BOOST_AUTO_TEST_SUITE_END()

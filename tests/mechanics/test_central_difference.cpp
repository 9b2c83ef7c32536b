// The shared integrator of both solvers (mechanics/central_difference.hpp): the energy that
// central differences conserve, the start of the corrected Eq 12, held dofs, restarts, the
// all-dof non-finite check, and the steady-state rule.

#include "mechanics/central_difference.hpp"
#include "mechanics/steady_state.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>

namespace {

// Two nodes joined by a linear spring k along x (node 0 may be held); the spring force into f_int.
struct Spring {
  double k, rest;
  void forces(const std::vector<double>& x, std::vector<double>& f) const {
    std::fill(f.begin(), f.end(), 0.0);
    const double s = k * (x[3] - x[0] - rest);
    f[0] += s;
    f[3] -= s;
  }
  double energy(const std::vector<double>& x) const { return 0.5 * k * std::pow(x[3] - x[0] - rest, 2); }
};

}  // namespace

BOOST_AUTO_TEST_SUITE(central_difference)

BOOST_AUTO_TEST_CASE(undamped_oscillator_keeps_the_discrete_energy_and_its_period) {
  const double m = 0.5, k = 200, dt = 1e-3;  // omega = sqrt(2k/m) = 28.3 1/s, omega dt = 0.028
  const Spring spring{k, 1.0};
  mechanics::CentralDifference cd({m, m}, {0, 0, 0, 1.1, 0, 0}, dt, 0.0);
  cd.energy().initial_strain = spring.energy(cd.positions());
  double worst = 0, start = 0;
  const double omega = std::sqrt(2 * k / m);
  const int steps = static_cast<int>(std::round(2 * M_PI / omega / dt));  // one period
  for (int s = 0; s < steps; ++s) {
    spring.forces(cd.positions(), cd.f_int());
    cd.update_velocities(false);
    cd.energy().strain = spring.energy(cd.positions());
    const double e = cd.energy().balance_error() / cd.energy().initial_strain;
    if (s == 0) start = e;
    worst = std::max(worst, std::abs(e - start));
    cd.update_positions();
  }
  // The start v_{-1/2} = -dt/2 F/m gives kinetic_balance = -sum dt^2 F^2 / 8m at step 0 (relative
  // to U_0 = k d^2 / 2, -dt^2 k / (2m) for the two nodes): booked as initial_kinetic_balance.
  BOOST_TEST(cd.energy().initial_kinetic_balance / cd.energy().initial_strain == -dt * dt * k / (2 * m),
             boost::test_tools::tolerance(1e-9));
  BOOST_TEST(std::abs(start) < 1e-15);
  // Linear forces: kinetic_balance + strain is exactly conserved from then on (papers/derivations.md §3b).
  BOOST_TEST(worst < 1e-12);
  // After one period the stretch is back within O((omega dt)^2) of its start (0.1 m).
  BOOST_TEST(std::abs(cd.positions()[3] - cd.positions()[0] - 1.1) < 0.1 * 2 * std::pow(omega * dt, 2));
  // Momentum: equal and opposite forces, equal masses.
  BOOST_TEST(std::abs(cd.latest_velocity()[0] + cd.latest_velocity()[3]) < 1e-12);
}

BOOST_AUTO_TEST_CASE(start_and_restart_follow_the_corrected_eq12) {
  const double m = 2.0, dt = 0.01;
  mechanics::CentralDifference cd({m, m}, {0, 0, 0, 1, 0, 0}, dt, 0.0);
  cd.fix_dof(0, 0);
  cd.f_int()[0] = 5.0;  // on a held dof: no motion
  cd.f_int()[3] = 4.0;
  cd.update_velocities(false);
  // v_{-1/2} = -dt/2 F/m, v_{1/2} = v_{-1/2} + dt F/m = +dt/2 F/m: v_0 = 0.
  BOOST_TEST(cd.view().v_prev_half[3] == -0.5 * dt * 4.0 / m);
  BOOST_TEST(cd.view().v_next_half[3] == 0.5 * dt * 4.0 / m);
  BOOST_TEST(cd.view().velocity(3) == 0.0);
  BOOST_TEST(cd.view().v_next_half[0] == 0.0);
  cd.update_positions();
  BOOST_TEST(cd.positions()[0] == 0.0);
  BOOST_TEST(cd.positions()[3] == 1.0 + 0.5 * dt * dt * 4.0 / m);
  cd.update_velocities(false);  // accelerating: v grows
  cd.update_positions();
  BOOST_TEST(cd.latest_velocity()[3] > 0.5 * dt * 4.0 / m);
  cd.restart_from_rest();  // next step from rest: v_n = 0 again
  cd.update_velocities(false);
  BOOST_TEST(cd.view().velocity(3) == 0.0);
  BOOST_TEST_REQUIRE(!cd.non_finite());
  // Damping c = alpha m under a dead load: with the trapezoid works the balance is an identity of
  // the scheme (papers/derivations.md §3b), and the work is F (x_n - x_0) exactly.
  mechanics::CentralDifference damped({m}, {0, 0, 0}, dt, 10.0);
  for (int s = 0; s < 100; ++s) {
    damped.f_ext()[0] = 1.0;  // the solver refills f_ext every step
    damped.update_velocities(false);
    damped.update_positions();
  }
  damped.f_ext()[0] = 1.0;
  damped.update_velocities(false);  // books the step to x_100
  const auto& e = damped.energy();
  BOOST_TEST(e.damping_dissipation > 0.1 * e.external_work);
  BOOST_TEST(e.external_work == 1.0 * damped.positions()[0], boost::test_tools::tolerance(1e-13));
  BOOST_TEST(std::abs(e.balance_error()) < 1e-13 * e.external_work);
}

BOOST_AUTO_TEST_CASE(a_non_finite_value_in_any_dof_is_seen) {
  for (int dof = 0; dof < 9; ++dof) {
    mechanics::CentralDifference cd({1, 1, 1}, std::vector<double>(9, 0.0), 1e-3, 0.0);
    cd.f_int()[dof] = std::numeric_limits<double>::quiet_NaN();
    cd.update_velocities(false);
    BOOST_TEST(cd.non_finite(), "dof " << dof);
  }
  mechanics::CentralDifference cd({1, 1, 1}, std::vector<double>(9, 0.0), 1e-3, 0.0);
  cd.f_extra()[8] = std::numeric_limits<double>::infinity();
  cd.update_velocities(true);
  BOOST_TEST(cd.non_finite());
}

BOOST_AUTO_TEST_CASE(steady_rule_needs_three_checks_in_a_row_on_its_cadence) {
  mechanics::SteadyRule rule(1e-3, 100.0);  // steady when |v| 2/alpha < 1e-3 |u|
  BOOST_TEST(!rule.due(0));
  BOOST_TEST(!rule.due(63));
  BOOST_TEST(rule.due(64));
  BOOST_TEST(!rule.check(1e-6, 1.0));  // 2e-8 < 1e-3: 1
  BOOST_TEST(!rule.check(1e-6, 1.0));  // 2
  BOOST_TEST(!rule.check(1.0, 1.0));   // reset
  BOOST_TEST(!rule.check(1e-6, 1.0));
  BOOST_TEST(!rule.check(1e-6, 1.0));
  BOOST_TEST(rule.check(1e-6, 1.0));  // three in a row
}

BOOST_AUTO_TEST_SUITE_END()

// The relative balance error's scale cannot vanish (issue #16): an unloaded membrane's energies
// and balance error are both round-off, and their ratio is no verdict.
BOOST_AUTO_TEST_SUITE(balance_scale)

BOOST_AUTO_TEST_CASE(round_off_energies_are_measured_against_the_floor) {
  mechanics::EnergyBook e;
  e.kinetic_balance = e.kinetic = 1e-28;  // round-off of an unloaded disc
  BOOST_TEST(e.relative_balance_error() == 1.0);           // against itself: "diverged"
  BOOST_TEST(e.relative_balance_error(1e-13) == 1e-15, boost::test_tools::tolerance(1e-12));  // against the floor
  // the peak energy seen keeps the scale when the current energies pass through zero
  e.kinetic_balance = e.kinetic = 0;
  e.strain = 0;
  e.external_work = 0;
  e.peak_energy = 2.0;
  e.damping_dissipation = 1.0;
  e.initial_strain = 0.0;
  BOOST_TEST(e.relative_balance_error() == 0.5);  // |1 - 0| / max(peak 2, dissipated 1)
}

BOOST_AUTO_TEST_SUITE_END()

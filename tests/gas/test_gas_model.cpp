// The gas model's invariants: orifice law, exact Jacobian vs finite differences, conservation
// of mass and energy in a closed system, and the closed forms of papers/physics.md §3.

#include "gas/integrators.hpp"
#include "gas/network.hpp"
#include "gas/orifice.hpp"

#include <boost/test/unit_test.hpp>

#include "archive/binary.hpp"

#include <cmath>
#include <cstring>

using namespace gas;

namespace {

// Two chambers in closure mode behind a reservoir, opened by a Velcro law (the paper's Fig 12).
NetworkSpec two_chamber_closure() {
  NetworkSpec n;
  n.gas = nitrogen();
  n.ambient_pressure = 101325;
  n.ambient_temperature = 300.68;
  const double v_star = M_PI * 0.012 * 0.012 * 0.1;
  CompartmentSpec c;
  c.mode = VolumeMode::closure;
  c.deployed_volume = v_star;
  c.volume = 0.05 * v_star;
  c.initial_temperature = 300.68;
  c.name = "c1";
  c.closure_upstream = -1;
  n.compartments.push_back(c);
  c.name = "c2";
  c.closure_upstream = 0;
  n.compartments.push_back(c);
  ConnectionSpec k;
  k.a = 0;
  k.b = 1;
  k.area = 2e-6;
  k.discharge = 0.8;
  k.velcro = true;
  k.ratio = 0.6;
  n.connections.push_back(k);
  n.supply.kind = SupplySpec::Kind::reservoir;
  n.supply.into = 0;
  n.supply.pressure = 101325 + 35000;
  n.supply.temperature = 300.68;
  n.supply.area = 1e-7;
  n.supply.discharge = 0.8;
  return n;
}

// Three rigid tanks at different states joined by orifices, with a vent and a mass-flow supply.
NetworkSpec rigid_chain(bool closed) {
  NetworkSpec n;
  n.gas = nitrogen();
  n.ambient_pressure = 1e4;
  const double p[3] = {3e5, 1.5e5, 0.9e5}, T[3] = {320, 290, 300}, V[3] = {1e-3, 2e-3, 0.5e-3};
  for (int j = 0; j < 3; ++j) {
    CompartmentSpec c;
    c.name = "t" + std::to_string(j);
    c.volume = V[j];
    c.initial_pressure = p[j];
    c.initial_temperature = T[j];
    n.compartments.push_back(c);
  }
  n.connections.push_back({0, 1, 3e-6, 0.7});
  n.connections.push_back({1, 2, 2e-6, 0.9});
  n.connections.push_back({0, 2, 1e-6, 0.6});
  if (!closed) {
    n.supply.kind = SupplySpec::Kind::mass_flow;
    n.supply.into = 1;
    n.supply.temperature = 310;
    n.supply.schedule = {{0, 1e-4}, {1, 3e-4}};
    n.vents.push_back({2, 1e-6, 0.8});
  }
  return n;
}

void check_jacobian(const GasModel& m, double t, std::vector<double> y) {
  const int n = m.size();
  std::vector<double> J(n * n), dfdt(n), fp(n), fm(n);
  m.jacobian(t, y.data(), J.data(), dfdt.data());
  double worst = 0;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
    std::vector<double> yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    m.rhs(t, yp.data(), fp.data());
    m.rhs(t, ym.data(), fm.data());
    double col = 0;
    for (int i = 0; i < n; ++i) col = std::max(col, std::abs(J[i * n + j]));
    for (int i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      worst = std::max(worst, std::abs(fd - J[i * n + j]) / std::max(col, 1e-300));
    }
  }
  BOOST_TEST_MESSAGE("max |J - J_fd| / max|J col| = " << worst);
  BOOST_TEST(worst <= 1e-6);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(gas_model)

BOOST_AUTO_TEST_CASE(orifice_law) {
  const GasProperties g = nitrogen();
  BOOST_TEST(g.critical_ratio() == 0.5283, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(g.choked_flow_function() == 0.6847, boost::test_tools::tolerance(1e-4));
  const double pu = 2e5, T = 300, cda = 1e-6;
  const double choked = cda * pu / std::sqrt(g.R * T) * 0.68473;
  BOOST_TEST(orifice_flow(pu, T, 0.0, T, cda, g) == choked, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(orifice_flow(pu, T, 0.5 * pu, T, cda, g) == orifice_flow(pu, T, 0.0, T, cda, g));  // choked
  // Continuous through r_c, zero at equal pressures, antisymmetric when reversed.
  const double rc = g.critical_ratio();
  const double exact_choked = cda * pu / std::sqrt(g.R * T) * g.choked_flow_function();
  BOOST_TEST(std::abs(orifice_flow(pu, T, rc * pu * (1 + 1e-9), T, cda, g) - exact_choked) <= 1e-6 * choked);
  BOOST_TEST(orifice_flow(pu, T, pu, T, cda, g) == 0.0);
  BOOST_TEST(orifice_flow(0.8 * pu, T, pu, 350.0, cda, g) == -orifice_flow(pu, 350.0, 0.8 * pu, T, cda, g));
  // Linear continuation near r = 1 is continuous at r_lin.
  const double r = linear_flow_ratio;
  BOOST_TEST(std::abs(flow_function(r * (1 - 1e-12), g) - flow_function(r * (1 + 1e-12), g)) <= 1e-9);
}

BOOST_AUTO_TEST_CASE(jacobian_matches_finite_differences) {
  {
    GasModel m(two_chamber_closure());
    std::vector<double> y = m.initial_state();
    check_jacobian(m, 0.0, y);
    // A later, partially open state: integrate a little.
    auto integ = Integrator::create(m, {"cvode_bdf", 1e-9, 1e-12});
    integ->reset(0.0, y.data());
    integ->advance_to(2.0);
    check_jacobian(m, 2.0, integ->state());
  }
  {
    GasModel m(rigid_chain(false));
    check_jacobian(m, 0.3, m.initial_state());
  }
}

BOOST_AUTO_TEST_CASE(closed_system_conserves_mass_and_energy) {
  GasModel m(rigid_chain(true));
  const std::vector<double> y0 = m.initial_state();
  auto totals = [&](const std::vector<double>& y) {
    double mass = 0, energy = 0;
    for (int j = 0; j < m.num_compartments(); ++j) {
      mass += y[2 * j] * m.mass_scale(j);
      energy += y[2 * j + 1] * m.energy_scale(j);
    }
    return std::pair{mass, energy};
  };
  for (const std::string name : {"cvode_bdf", "rk8pd", "msbdf"}) {
    auto integ = Integrator::create(m, {name, 1e-10, 1e-13});
    integ->reset(0.0, y0.data());
    integ->advance_to(5.0);
    const auto [m0, e0] = totals(y0);
    const auto [m1, e1] = totals(integ->state());
    BOOST_TEST_MESSAGE(name << ": mass " << std::abs(m1 / m0 - 1) << ", energy " << std::abs(e1 / e0 - 1));
    BOOST_TEST(std::abs(m1 / m0 - 1) <= 1e-10);
    BOOST_TEST(std::abs(e1 / e0 - 1) <= 1e-10);
    // and the pressures equalise
    const GasState s = m.evaluate(5.0, integ->state().data());
    BOOST_TEST(std::abs(s.P[0] / s.P[2] - 1) <= 1e-3);
  }
}

BOOST_AUTO_TEST_CASE(bad_input_names_the_key) {
  auto message = [](NetworkSpec n) {
    try {
      validate(n);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  NetworkSpec n = two_chamber_closure();
  n.connections[0].ratio = 1.0;
  BOOST_TEST(message(n).find("connections[0].opening.ratio") == 0);
  n = two_chamber_closure();
  n.compartments[1].deployed_volume = -1;
  BOOST_TEST(message(n).find("compartments[1].deployed_volume") == 0);
  n = two_chamber_closure();
  n.supply.pressure = 9e4;
  BOOST_TEST(message(n).find("supply.pressure") == 0);
  n = rigid_chain(true);
  n.compartments[0].initial_temperature = -3;
  BOOST_TEST(message(n).find("compartments[0].initial_temperature") == 0);
  n = rigid_chain(true);
  n.connections[1].area = -1e-6;
  BOOST_TEST(message(n).find("connections[1].area") == 0);
}

BOOST_AUTO_TEST_SUITE_END()

// A coupled run's contract with the integrators (apps/gas_coupling.cpp, README "Checkpoint and
// resume"): restarted at each step where the structure's volume jumps, (1) an event whose g the
// jump takes through zero fires at that step, and (2) an integrator saved between two steps and
// loaded into a fresh one continues to the same bits as one never saved, for CVODE, ARKODE and
// GSL (one-step and multistep).
BOOST_AUTO_TEST_CASE(restart_here_fires_crossed_events_and_resumes_bit_identically) {
  NetworkSpec n;
  n.gas = nitrogen();
  n.ambient_pressure = 101325;
  n.ambient_temperature = 300;
  for (const char* name : {"c0", "c1"}) {
    CompartmentSpec c;
    c.name = name;
    c.mode = VolumeMode::structure;
    c.volume = 4e-5;
    c.deployed_volume = 1e-4;
    c.initial_pressure = 101325;
    c.initial_temperature = 300;
    n.compartments.push_back(c);
  }
  ConnectionSpec k;
  k.a = 0, k.b = 1, k.area = 2e-6, k.discharge = 0.8, k.velcro = true, k.ratio = 0.5;
  n.connections.push_back(k);
  n.supply.kind = SupplySpec::Kind::reservoir;
  n.supply.into = 0, n.supply.pressure = 136325, n.supply.temperature = 300, n.supply.area = 1e-7, n.supply.discharge = 0.8;
  // V of c0 per step: below r V* for three steps, then above (the opening), growing on.
  const double v0[] = {4e-5, 4.2e-5, 4.4e-5, 5.2e-5, 5.5e-5, 5.9e-5};
  const double dt = 1e-4;
  auto step = [&](GasModel& m, Integrator& in, int s) {
    m.set_structure_volume(0, v0[s], s == 0 ? 0.0 : (v0[s] - v0[s - 1]) / dt);
    m.set_structure_volume(1, 4e-5, 0.0);
    in.restart_here();
    in.advance_to((s + 1) * dt);
  };
  for (const char* name : {"cvode_bdf", "cvode_adams", "arkode_erk", "rkf45", "msbdf"}) {
    BOOST_TEST_CONTEXT(name) {
      IntegratorSettings st;
      st.name = name;
      GasModel ma(n), mb(n);
      auto a = Integrator::create(ma, st), b = Integrator::create(mb, st);
      a->reset(0.0, ma.initial_state().data());
      b->reset(0.0, mb.initial_state().data());
      for (int s = 0; s < 3; ++s) step(ma, *a, s);
      BOOST_TEST(a->events().empty());
      archive::Writer w;
      a->save_state(w);
      archive::Reader r(w.bytes().data(), w.bytes().size());
      b->load_state(r);
      BOOST_TEST(r.at_end());
      for (int s = 3; s < 6; ++s) {
        step(ma, *a, s);
        step(mb, *b, s);
      }
      BOOST_TEST_REQUIRE(a->events().size() == 1u);
      BOOST_TEST(a->events()[0].time == 3 * dt);  // the step at which V jumped past r V*
      BOOST_TEST_REQUIRE(b->events().size() == 1u);
      BOOST_TEST(b->events()[0].time == a->events()[0].time);
      BOOST_TEST(std::memcmp(a->state().data(), b->state().data(), a->state().size() * sizeof(double)) == 0);
      BOOST_TEST(a->counters().rhs == b->counters().rhs);
      BOOST_TEST(a->time() == b->time());
    }
  }
}

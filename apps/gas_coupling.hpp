#pragma once
// The structure-gas coupling of a run (papers/physics.md §3 volume mode `structure`), shared by the
// spring-mass and the FE drivers: each step the compartment volumes V_j at x_n (and
// dV_j/dt = (V_j - V_j,prev)/dt) go to the gas model, the gas is advanced to t_n (its integrator
// sub-steps as it needs), and the gauge pressures p_j - p_a come back for the membrane loads.

#include "gas/integrators.hpp"
#include "gas/network.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

namespace inflate_app {

class GasCoupling {
 public:
  GasCoupling(const gas::NetworkSpec& spec, const gas::IntegratorSettings& settings);
  // volumes: #compartments [m^3] at time t [s]; dt [s] the membrane step (first = true at t_0:
  // dV/dt = 0). Throws gas::IntegrationFailure if the integrator fails.
  void advance(double t, double dt, bool first, const std::vector<double>& volumes);
  // p_j - p_a [Pa] after the last advance.
  double gauge_pressure(int j) const { return gauge_[j]; }
  int num_compartments() const { return static_cast<int>(gauge_.size()); }
  // gas_events (name, time) and gas_rhs_evaluations.
  void add_summary(nlohmann::json& summary) const;
  // Checkpoint: the last volumes (dV/dt of the next step), the pressures and the integrator.
  void save_state(archive::Writer& w) const;
  void load_state(archive::Reader& r);

 private:
  template <class A>
  void state(A& a);
  std::unique_ptr<gas::GasModel> model_;
  std::unique_ptr<gas::Integrator> integrator_;
  std::vector<double> previous_, gauge_;
  double ambient_ = 0;
};

}  // namespace inflate_app

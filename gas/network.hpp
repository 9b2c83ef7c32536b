#pragma once
// The multi-compartment control-volume gas model (papers/physics.md §3, Eq 13-24).
//
// Each compartment j holds state (m_j, U_j = m_j c_v T_j); pressure from the gas law
// P V = m R T = (k - 1) U (Eq 13). Mass balance (Eq 14) and energy balance of an adiabatic open
// system (Eq 19): dU_j/dt = sum_in c_p T_up mdot - sum_out c_p T_j mdot - P_j dV_j/dt.
// Volume modes: rigid; prescribed V(t); the paper's closure (Eq 22-23), P_j = P_a + (P_i - P_a)
// V_j/V_j* up to V_j = V_j* and rigid beyond; supplied by a structure each step (V, dV/dt).
// Connections are orifices (Eq 15-17), optionally opened by the Velcro/kink law (Eq 18, corrected):
// A_ij = A clamp((V_i/V_i* - r_i)/(1 - r_i), 0, 1).

#include "archive/binary.hpp"
#include "gas/gas_properties.hpp"

#include <string>
#include <utility>
#include <vector>

namespace gas {

enum class VolumeMode { rigid, prescribed, closure, structure };

struct CompartmentSpec {
  std::string name;
  VolumeMode mode = VolumeMode::rigid;
  double volume = 0;           // rigid: V; structure: initial V; closure: initial (folded) V [m^3]
  double deployed_volume = 0;  // V* [m^3] (closure; Velcro openings that watch this compartment)
  std::vector<std::pair<double, double>> volume_schedule;  // prescribed: (t [s], V [m^3]), linear
  int closure_upstream = -1;   // closure: compartment whose pressure is P_i; -1 = the supply
  double initial_pressure = 0;     // [Pa] (closure: derived from Eq 22 instead)
  double initial_temperature = 0;  // [K]
};

struct ConnectionSpec {
  int a = -1, b = -1;          // compartments joined (flow positive a -> b)
  double area = 0;             // full orifice area A [m^2]
  double discharge = 1;        // C_d [-]
  bool velcro = false;         // Eq 18 opening law
  int opened_by = -1;          // compartment i whose volume opens it (default a)
  double ratio = 0;            // r_i in [0, 1)
};

struct SupplySpec {
  enum class Kind { none, reservoir, mass_flow } kind = Kind::none;
  int into = -1;
  double pressure = 0;     // reservoir P_s [Pa] (regulated: constant)
  double temperature = 0;  // T_s [K]
  double area = 0;         // inlet orifice A [m^2]
  double discharge = 1;    // C_d
  std::vector<std::pair<double, double>> schedule;  // mass_flow: (t [s], mdot [kg/s]), linear
};

struct VentSpec {
  int from = -1;
  double area = 0;       // [m^2]
  double discharge = 1;  // C_d
};

struct NetworkSpec {
  GasProperties gas;
  double ambient_pressure = 0;      // P_a [Pa]
  double ambient_temperature = 300; // [K], for ambient gas drawn in through a vent
  std::vector<CompartmentSpec> compartments;
  std::vector<ConnectionSpec> connections;
  SupplySpec supply;
  std::vector<VentSpec> vents;
};

// The most compartments a network may have: the right-hand side keeps its per-compartment
// values on the stack and the implicit integrators factor a dense 2n x 2n Jacobian.
constexpr int max_compartments = 64;

// Throws std::invalid_argument("<key>: <problem>") for the first invalid value (negative volumes,
// areas, masses or temperatures, r outside [0, 1), a supply below ambient with nothing to vent,
// more than max_compartments, closure upstreams that form a cycle...): everything GasModel needs,
// so that a scene is refused before any output exists.
void validate(const NetworkSpec& net);

// Quantities derived from a state, per compartment / connection.
struct GasState {
  std::vector<double> m, T, P, V, Vdot;   // [kg], [K], [Pa], [m^3], [m^3/s]
  std::vector<double> connection_flow;    // [kg/s], positive a -> b
  std::vector<double> connection_area;    // effective open area A_ij [m^2] (before C_d)
  double supply_flow = 0;                 // [kg/s] into supply.into
  std::vector<double> vent_flow;          // [kg/s] out of the compartment
};

// The right-hand side of the ODE system and its exact Jacobian. State y (size 2n) is scaled:
// y_2j = m_j / m_ref_j, y_2j+1 = U_j / U_ref_j, so that one absolute tolerance fits all.
class GasModel {
 public:
  explicit GasModel(NetworkSpec spec);

  int size() const { return 2 * n_; }
  int num_compartments() const { return n_; }
  const NetworkSpec& spec() const { return spec_; }
  std::vector<double> initial_state() const;

  // dy/dt at (t, y). No allocation for double.
  void rhs(double t, const double* y, double* dydt) const;
  // J = d(dy/dt)/dy (row-major size()^2) and d(dy/dt)/dt (size()), exact (forward-mode AD).
  void jacobian(double t, const double* y, double* J, double* dfdt) const;

  // Events: Velcro openings g = V_i/V_i* - r_i, then closure deployments g = V_j/V_j* - 1.
  int num_events() const { return static_cast<int>(event_kind_.size()); }
  void events(double t, const double* y, double* g) const;
  std::string event_name(int e) const;
  // Each event is located once: after it fires it is disarmed (g = +1), so that the asymptotic
  // approach of a compartment to V* (numerical noise around g = 0) does not fire it again.
  void disarm_event(int e) const { armed_.at(e) = 0; }
  void arm_all_events() const { armed_.assign(event_kind_.size(), 1); }

  GasState evaluate(double t, const double* y) const;

  // Structure coupling (mode structure): the volume and its rate for compartment j.
  void set_structure_volume(int j, double volume, double volume_rate);

  // Evaluation counters (reset by the integrators at the start of a run).
  mutable long rhs_evaluations = 0;
  mutable long jacobian_evaluations = 0;

  // Checkpoint: the armed events, the structure's volumes and the counters.
  void save_state(archive::Writer& w) const;
  void load_state(archive::Reader& r);

  double mass_scale(int j) const { return m_ref_[j]; }
  double energy_scale(int j) const { return u_ref_[j]; }

 private:
  template <class A>
  void state(A& a);
  template <class S>
  void rhs_impl(double t, const S* y, S* dydt, const S* time = nullptr, GasState* diag = nullptr) const;
  template <class S>
  void volumes(double t, const S* m, const S* U, S* P, S* V, bool* rigid_now) const;

  NetworkSpec spec_;
  int n_ = 0;
  std::vector<int> order_;  // compartments in closure-upstream order
  std::vector<double> m_ref_, u_ref_;
  std::vector<double> struct_v_, struct_vdot_;
  std::vector<std::pair<int, int>> event_kind_;  // (0 = velcro connection, 1 = deployment), index
  mutable std::vector<char> armed_;
};

double schedule_value(const std::vector<std::pair<double, double>>& s, double t);
double schedule_slope(const std::vector<std::pair<double, double>>& s, double t);

}  // namespace gas

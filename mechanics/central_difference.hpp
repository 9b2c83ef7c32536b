#pragma once
// Explicit central differences (papers/physics.md §1, Eq 7-11 with c = alpha m and the corrected start of
// Eq 12) and the energy bookkeeping that comes with them: the time integrator of both solvers
// (springmass::Simulation, fem_reference::ExplicitSolver; fem_reference::DistributedExplicitSolver
// uses the per-dof kernel below on its owned range). A solver owns one CentralDifference, fills
// its force arrays at x_n and calls update_velocities() then update_positions(); what differs
// between the solvers is only how the forces and the masses are computed.
//
// Eq 11, (M/dt^2 + C/2dt) x_{n+1} = F_n + 2M/dt^2 x_n - (M/dt^2 - C/2dt) x_{n-1} with C = alpha M,
// is advanced in its algebraically identical half-step velocity form
//   v_{n+1/2} = ((1 - alpha dt/2) v_{n-1/2} + dt F_n/m) / (1 + alpha dt/2),  x_{n+1} = x_n + dt v_{n+1/2}
// (papers/derivations.md), which avoids the round-off of differencing absolute positions.
// Start: x_0 = the given (folded) configuration, v_0 = 0, x_{-1} = x_0 + dt^2/2 F_0/m, i.e.
// v_{-1/2} = -dt/2 F_0/m.

#include "archive/binary.hpp"
#include "mechanics/parallel.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace mechanics {

// Energies [J] at time t_n. The balance kinetic_balance + strain + dissipated - external_work -
// contact_work - initial strain - initial kinetic_balance is zero to round-off for linear forces
// and to the O(dt^2) error of the scheme otherwise (papers/derivations.md §3b).
struct EnergyBook {
  double kinetic = 0;              // 1/2 m v_n.v_n, v_n = (v_{n-1/2} + v_{n+1/2})/2: the kinetic energy
  // 1/2 m v_{n-1/2}.v_{n+1/2}: the kinetic part of the energy that central differences conserve
  // exactly for linear forces (papers/derivations.md §3b). It differs from `kinetic` by
  // m (dt a)^2/8, which for modes near the stability limit (omega dt -> 2) is of the order of
  // their whole energy: a folded membrane that snaps open excites them, and a balance written with
  // `kinetic` then drifts by ~10 % although the motion is right.
  double kinetic_balance = 0;
  double strain = 0;               // strain energy at x_n (set by the solver when observed)
  // Works from x_0 to x_n, each step's by the trapezoid rule, 1/2 (F_k + F_{k+1}) . (x_{k+1} - x_k):
  // the companion of kinetic_balance, with which the balance is an identity of the scheme.
  double external_work = 0;        // of pressure and other external (body) forces
  double damping_dissipation = 0;  // removed by c = alpha m
  double initial_strain = 0;       // strain energy at t_0 (non-zero for folded states)
  double initial_kinetic_balance = 0;  // at t_0: -1/8 m (dt F_0/m)^2 from the start v_{-1/2} = -dt F_0/2m
  double contact_work = 0;         // of the extra (contact, hinge) forces: minus the penalty energy
                                   // stored and the contact damping dissipated
  // Removed by kinetic damping: at each restart from rest, the balance kinetic energy the step
  // would have had, 1/2 m v_{n-1/2}.v_{n+1/2} without the restart, minus the one it has.
  double kinetic_damping_dissipation = 0;
  // The first half of the last step's trapezoid, 1/2 dt F_n . v_{n+1/2} (and the damping's), [J]:
  // booked with the next step.
  double carry_external = 0, carry_contact = 0, carry_damping = 0;
  double peak_energy = 0;          // the largest kinetic + strain booked so far (book_step)
  double balance_error() const {
    return kinetic_balance + strain + damping_dissipation + kinetic_damping_dissipation - external_work - contact_work -
           initial_strain - initial_kinetic_balance;
  }
  // |balance error| over a scale that cannot vanish: the largest of the work done (external,
  // contact), the energy dissipated, the initial strain energy, the current and the peak
  // kinetic + strain energy, and `floor` [J], an energy of the problem below which nothing is
  // physical (the run loop passes Model::energy_floor()). Dividing by the current energies alone
  // declared an unloaded disc diverged: its energies are round-off (~1e-28 J), and so is the
  // error, and their ratio is anything (papers/derivations.md §4, divergence).
  double relative_balance_error(double floor = 0) const;
};

// Sums of one velocity update over a range of dofs (a distributed solver adds them over ranks).
// "old"/"new": dotted with v_{n-1/2} / v_{n+1/2}, the halves of the trapezoid rule.
struct StepSums {
  double kinetic2 = 0;          // sum m v_n.v_n
  double kinetic2_balance = 0;  // sum m v_{n-1/2}.v_{n+1/2}
  double ext_old = 0, ext_new = 0;          // F_ext,n . v_{n-+1/2} [W]
  double extra_old = 0, extra_new = 0;      // F_extra,n . v_{n-+1/2} [W]
  double damping_old = 0, damping_new = 0;  // sum m v_n . v_{n-+1/2} (x alpha: the damping power) [W s]
  StepSums& operator+=(const StepSums& o) {
    kinetic2 += o.kinetic2;
    kinetic2_balance += o.kinetic2_balance;
    ext_old += o.ext_old;
    ext_new += o.ext_new;
    extra_old += o.extra_old;
    extra_new += o.extra_new;
    damping_old += o.damping_old;
    damping_new += o.damping_new;
    return *this;
  }
};

// The per-dof kernel of Eq 11 over dofs [0, ndof): v_new = keep v_old + gain F/m (0 on held dofs,
// inv_mass = 0), F = f_int + f_ext + f_extra (f_extra may be null); mass_of_dof(i) [kg]. With
// start = true, v_old is first set to the start of the corrected Eq 12, -dt/2 F/m.
// On threads in blocks of 3 kBlock dofs, the sums reduced in block order (mechanics::blocked_sum):
// the same for any thread count.
template <class MassOfDof>
StepSums central_difference_velocities(std::size_t ndof, const double* f_int, const double* f_ext,
                                       const double* f_extra, const double* inv_mass, MassOfDof mass_of_dof,
                                       double* v_old, double* v_new, double dt, double alpha, bool start) {
  const double beta = 0.5 * alpha * dt;
  const double keep = (1 - beta) / (1 + beta), gain = dt / (1 + beta);
  return blocked_sum<StepSums>(static_cast<long>(ndof), 3 * kBlock, [&](long begin, long end) {
  if (start)
    for (long i = begin; i < end; ++i)
      v_old[i] = -0.5 * dt * (f_int[i] + f_ext[i] + (f_extra ? f_extra[i] : 0.0)) * inv_mass[i];
  StepSums s;
  for (long i = begin; i < end; ++i) {
    const double im = inv_mass[i];
    const double fe = f_extra ? f_extra[i] : 0.0;
    const double vn = keep * v_old[i] + gain * (f_int[i] + f_ext[i] + fe) * im;  // Eq 11
    v_new[i] = im == 0 ? 0.0 : vn;
    const double vmid = 0.5 * (v_old[i] + v_new[i]);
    const double m = mass_of_dof(i);
    s.kinetic2 += m * vmid * vmid;
    s.kinetic2_balance += m * v_old[i] * v_new[i];
    s.ext_old += f_ext[i] * v_old[i];
    s.ext_new += f_ext[i] * v_new[i];
    s.extra_old += fe * v_old[i];
    s.extra_new += fe * v_new[i];
    s.damping_old += m * vmid * v_old[i];
    s.damping_new += m * vmid * v_new[i];
  }
  return s;
  });
}

// Books one step's sums [J]: kinetic energies at t_n, and the works and dissipation of the step
// from x_{n-1} to x_n completed (the trapezoid's second half). first: the run's first step (the
// initial kinetic_balance is kept); restart: the step to x_n is closed with the left rule (twice
// its first half), for a velocity reset whose v_{n-1/2} is lost (CentralDifference keeps it: a
// kinetic-damping restart books the step as it would have been, see kinetic_damping_dissipation).
void book_step(EnergyBook& book, const StepSums& sums, double dt, double alpha, bool first, bool restart);

// The state at time t_n handed to an observer (output, history) before x advances.
struct StepView {
  double time = 0;
  long step = 0;
  const double* x = nullptr;             // #nodes*3 positions x_n [m]
  const double* v_prev_half = nullptr;   // v_{n-1/2} [m/s]
  const double* v_next_half = nullptr;   // v_{n+1/2} [m/s]
  double dt = 0;
  // v_n = (v_{n-1/2} + v_{n+1/2})/2, a_n = (v_{n+1/2} - v_{n-1/2})/dt
  double velocity(int dof) const { return 0.5 * (v_prev_half[dof] + v_next_half[dof]); }
  double acceleration(int dof) const { return (v_next_half[dof] - v_prev_half[dof]) / dt; }
};

// The integrator state of a serial solver: positions, half-step velocities, the three force
// arrays (internal, external = pressure, extra = contact and drives), lumped masses, held dofs.
class CentralDifference {
 public:
  // masses: #nodes [kg]; x0: #nodes*3 [m]; dt [s] > 0; alpha [1/s] >= 0.
  CentralDifference(std::vector<double> masses, std::vector<double> x0, double dt, double alpha);

  void fix_dof(int node, int component);  // component 0,1,2 = x,y,z; the position is held
  void add_node_mass(int node, double mass);  // [kg], before the first step
  // A dead load held until changed, e.g. gravity m_i g (#nodes*3 [N]; empty = none): added to the
  // solver's f_ext at every step, so that its work is booked as external_work.
  void set_body_force(const std::vector<double>& f);  // copied: no allocation at the same size
  // A velocity filter run after each velocity update, before the positions advance: it may
  // change v_{n+1/2} in place given x_n and dt (e.g. the continuous-collision filter of the
  // contact model). A change dv on a dof is booked as the force m dv (1 + alpha dt/2)/dt of that
  // step in the extra forces (contact_work), so that the energy book stays an identity.
  using VelocityFilter = std::function<void(const double* x, double* v, double dt)>;
  void set_velocity_filter(VelocityFilter filter) { filter_ = std::move(filter); }
  // Elastic forces beside the solver's own (the cables, mechanics/cable.hpp): fn(x, f) adds its
  // forces at x to f (#nodes*3 [N]) and returns its strain energy [J]. They are added to f_int
  // at every step, so that their energy is strain energy of the book (elastic_energy() at x_n,
  // which the solver adds to EnergyBook::strain); set before the first step: the energy at x_0
  // joins the initial strain energy.
  using ElasticForces = std::function<double(const double* x, double* f)>;
  void set_elastic_forces(ElasticForces fn);
  double elastic_energy() const { return elastic_energy_; }  // [J] at x_n of the last force evaluation
  // Kinetic damping (dynamic relaxation): the next step starts again from rest at x_n, with the
  // start of the corrected Eq 12 (all velocities set to zero first).
  void restart_from_rest() { restart_ = true; }

  // The forces at x_n, filled by the solver before update_velocities() (#nodes*3 [N]). The solver
  // zeroes them; f_extra is used only if use_extra is set.
  std::vector<double>& f_int() { return f_int_; }
  std::vector<double>& f_ext() { return f_ext_; }
  std::vector<double>& f_extra() { return f_extra_; }
  const std::vector<double>& f_int() const { return f_int_; }
  const std::vector<double>& f_ext() const { return f_ext_; }
  const std::vector<double>& f_extra() const { return f_extra_; }
  // v_{n+1/2} from the forces at x_n (Eq 11, or the start of Eq 12 first), and the energy book.
  void update_velocities(bool use_extra);
  // The state at t_n between the two updates (positions x_n, v_{n-1/2}, v_{n+1/2}).
  StepView view() const;
  // x_{n+1} = x_n + dt v_{n+1/2}; t advances.
  void update_positions();

  double time() const { return time_; }
  long steps_taken() const { return step_; }
  double dt() const { return dt_; }
  double damping_alpha() const { return alpha_; }
  const std::vector<double>& positions() const { return x_; }  // x_n, #nodes*3 [m]
  const std::vector<double>& masses() const { return mass_; }  // #nodes [kg]
  // After a step: v_{n+1/2} of the step just taken (latest) and v_{n-1/2} before it [m/s].
  const std::vector<double>& latest_velocity() const { return v_old_; }
  const std::vector<double>& previous_velocity() const { return v_new_; }
  bool free_dof(int dof) const { return inv_mass_[dof] != 0; }
  EnergyBook& energy() { return energy_; }
  const EnergyBook& energy() const { return energy_; }
  bool started() const { return started_; }
  // True once a non-finite value has appeared in any dof's velocity sum (the run has diverged).
  bool non_finite() const { return non_finite_; }
  // |F_int + F_ext + F_extra| / |F_ext| over the free dofs at x_n of the last step.
  double relative_residual() const;

  // Checkpoint (apps/checkpoint.hpp), between two steps: x_n, both half-step velocities (the
  // next step reads v_{n-1/2}; kinetic damping reads the one before), the masses and held dofs
  // (stages hold more), the dead load, the forces of the last step (relative_residual), the
  // time and step as accumulated (t += dt, not n dt), the flags and the whole energy book with
  // its carried trapezoid halves. The filter and the elastic forces are functions set up again
  // by the run.
  void save_state(archive::Writer& w) const;
  void load_state(archive::Reader& r);

 private:
  template <class A>
  void state(A& a);
  void apply_filter(StepSums& s, bool use_extra);
  std::vector<double> mass_;      // #nodes
  std::vector<double> inv_mass_;  // #nodes*3, 0 on fixed dofs
  std::vector<double> x_, v_old_, v_new_, f_int_, f_ext_, f_extra_;
  std::vector<double> f_body_;    // #nodes*3 or empty
  VelocityFilter filter_;
  ElasticForces elastic_;
  double elastic_energy_ = 0;
  std::vector<double> v_unfiltered_;  // v_{n+1/2} before the filter
  std::vector<double> v_unrestarted_;  // a restart: v_{n+1/2} as it would have been without it
  double dt_, alpha_;
  double time_ = 0;
  long step_ = 0;
  bool started_ = false, restart_ = false, non_finite_ = false;
  EnergyBook energy_;
};

}  // namespace mechanics

#pragma once
// Kinetic damping for dynamic relaxation (papers/hinge_law.md §8): after each step of an
// undamped explicit solver, restart it from rest once the kinetic energy of the watched nodes has
// fallen for `falling_steps` consecutive steps (a peak of the mode carrying the motion is its
// pass through equilibrium). One rule for springmass::Simulation and
// fem_reference::ExplicitSolver: any solver with kinetic_energy(nodes) and restart_from_rest().

#include <vector>

namespace mechanics {

class KineticDamping {
 public:
  // falling_steps = 1 restarts at the first falling step; 3 ignores a per-step ripple.
  explicit KineticDamping(int falling_steps = 3) : falling_steps_(falling_steps) {}

  // Call after each step; returns true if it restarted the solver.
  template <class Solver>
  bool after_step(Solver& solver, const std::vector<int>& nodes) {
    const double ke = solver.kinetic_energy(nodes);
    falling_ = ke < ke_prev_ ? falling_ + 1 : 0;
    ke_prev_ = ke;
    if (falling_ < falling_steps_) return false;
    solver.restart_from_rest();
    ke_prev_ = 0;
    falling_ = 0;
    ++restarts_;
    return true;
  }

  long restarts() const { return restarts_; }
  // Checkpoint: the falling count and the last energy decide the next restart.
  template <class A>
  void state(A& a) {
    a.section("kinetic_damping");
    a.io(falling_).io(ke_prev_).io(restarts_);
  }

 private:
  int falling_steps_;
  int falling_ = 0;
  double ke_prev_ = 0;
  long restarts_ = 0;
};

}  // namespace mechanics

#pragma once
// The steady-state rule of a damped relaxation (c = alpha m), one rule for every run and solver:
// the remaining change of a damped solution is ~ |v| / (alpha/2), so the state counts as steady
// once max_i |v_i| (2/alpha) < tolerance max_i |u_i| at `needed` consecutive checks (so that the
// turning point of an oscillation does not count). Checked every `interval` steps once the loads
// are fully applied (the run loop, apps/run_loop.hpp; fem_reference::relax_to_steady).

namespace mechanics {

class SteadyRule {
 public:
  static constexpr long interval = 64;  // steps between checks

  // tolerance [-] > 0; alpha [1/s] > 0.
  SteadyRule(double tolerance, double alpha, int needed = 3) : tolerance_(tolerance), alpha_(alpha), needed_(needed) {}

  bool due(long step) const { return step > 0 && step % interval == 0; }
  // max_speed [m/s], max_displacement [m] at a due step; true once steady.
  bool check(double max_speed, double max_displacement) {
    checks_ = max_speed * 2.0 / alpha_ < tolerance_ * max_displacement ? checks_ + 1 : 0;
    return checks_ >= needed_;
  }
  // Checkpoint: the checks in a row so far.
  template <class A>
  void state(A& a) {
    a.section("steady_rule");
    a.io(checks_);
  }

 private:
  double tolerance_, alpha_;
  int needed_;
  int checks_ = 0;
};

}  // namespace mechanics

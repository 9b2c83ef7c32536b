#pragma once
// Integrators for the gas model behind one interface: GSL gsl_odeiv2 (rk2, rk4, rkf45, rkck,
// rk8pd, msadams, msbdf) and SUNDIALS (CVODE BDF and Adams, ARKODE ERK). Fixed step (explicit
// Runge-Kutta only) or adaptive. Events (Velcro openings, closure deployments; GasModel::events)
// are located — root finding in SUNDIALS, bracketing plus bisection for GSL — and the integrator
// restarts at each, so that no step straddles a kink of the right-hand side.

#include "gas/network.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gas {

struct IntegratorSettings {
  std::string name = "cvode_bdf";  // see integrator_names()
  double rtol = 1e-8;              // relative tolerance (adaptive)
  double atol = 1e-10;             // absolute tolerance on the scaled state (adaptive)
  double fixed_step = 0;           // > 0: fixed step [s] (rk2 rk4 rkf45 rkck rk8pd arkode_erk)
  double initial_step = 1e-6;      // first step of adaptive methods [s]
  long max_steps = 20000000;       // per run
};

const std::vector<std::string>& integrator_names();

struct Counters {
  long rhs = 0;       // right-hand-side evaluations (our own count, including event location)
  long jacobian = 0;  // Jacobian evaluations
  long steps = 0;     // accepted internal steps
};

struct EventRecord {
  int event = -1;
  std::string name;
  double time = 0;  // [s]
};

// An integrator that failed (GSL_ENOPROG, CV_TOO_MUCH_WORK, ...): names the integrator, the time
// and the state.
class IntegrationFailure : public std::runtime_error {
 public:
  IntegrationFailure(const std::string& integrator, double t, const std::string& what)
      : std::runtime_error(integrator + " failed at t = " + std::to_string(t) + " s: " + what), time(t) {}
  double time;
};

class Integrator {
 public:
  static std::unique_ptr<Integrator> create(GasModel& model, const IntegratorSettings& settings);
  virtual ~Integrator() = default;

  // (Re)starts at (t, y); y has model.size() scaled entries.
  void reset(double t, const double* y);
  // Advances to exactly t_target, locating and recording events on the way.
  void advance_to(double t_target);
  // Re-initialises at the current (t, y): the right-hand side changed here (a coupled
  // structure's new V and dV/dt), so no history of the old one is carried on. An armed event
  // whose g the change took from < 0 (at the end of the last advance) to >= 0 fires here, at t:
  // no step after the jump sees it cross. After it the integrator's state is t, y, the events
  // and GSL's step size: all that save_state writes, so that a run restarted at every coupling
  // step resumes bit-identically with every integrator (CVODE and ARKODE have no public way to
  // restore their history).
  void restart_here();
  // Checkpoint (apps/checkpoint.hpp) of the model too; load_state ends with restart_here().
  void save_state(archive::Writer& w) const;
  void load_state(archive::Reader& r);

  double time() const { return t_; }
  const std::vector<double>& state() const { return y_; }
  Counters counters() const;
  const std::vector<EventRecord>& events() const { return events_; }
  const std::string& name() const { return settings_.name; }

 protected:
  Integrator(GasModel& model, const IntegratorSettings& settings);
  // Integrate from (t_, y_) toward t_target; stop at the first event root if one comes first.
  // Returns the event index or -1; updates t_, y_.
  virtual int step_toward(double t_target) = 0;
  virtual void restart() = 0;  // re-initialise at (t_, y_)
  virtual void save_extra(archive::Writer&) const {}  // what restart() keeps (GSL: the step size)
  virtual void load_extra(archive::Reader&) {}
  std::string state_text() const;
  template <class A>
  void state(A& a);

  GasModel& model_;
  IntegratorSettings settings_;
  double t_ = 0;
  std::vector<double> y_;
  std::vector<EventRecord> events_;
  std::vector<double> g_end_;  // the events' g at the end of the last reset or advance
  std::vector<double> g_now_;  // restart_here's scratch (no allocation per coupling step)
  long steps_ = 0;
  long rhs0_ = 0, jac0_ = 0;
};

}  // namespace gas

namespace gas {

// A whole run: the state at each output time (the first is t0), the events and the cost.
struct Trajectory {
  std::vector<double> t;
  std::vector<std::vector<double>> y;  // scaled states
  std::vector<EventRecord> events;
  Counters counters;
  double wall_time_s = 0;
  bool complete = true;
  std::string failure;  // the integrator's diagnostic when !complete
};

// Integrates from the model's initial state (or y0 if given) over the increasing output times.
// A failing integrator ends the trajectory early (complete = false, failure set) rather than
// throwing, so that what was computed is kept.
Trajectory integrate(GasModel& model, const IntegratorSettings& settings, const std::vector<double>& times,
                     const std::vector<double>* y0 = nullptr);

}  // namespace gas

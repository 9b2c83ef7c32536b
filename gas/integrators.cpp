#include "gas/integrators.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gas {

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names = {"rk2",     "rk4",       "rkf45",       "rkck",      "rk8pd",
                                                 "msadams", "msbdf",     "cvode_bdf",   "cvode_adams",
                                                 "arkode_erk"};
  return names;
}

Integrator::Integrator(GasModel& model, const IntegratorSettings& settings) : model_(model), settings_(settings) {
  y_.resize(model.size());
  rhs0_ = model.rhs_evaluations;
  jac0_ = model.jacobian_evaluations;
}

Counters Integrator::counters() const {
  Counters c;
  c.rhs = model_.rhs_evaluations - rhs0_;
  c.jacobian = model_.jacobian_evaluations - jac0_;
  c.steps = steps_;
  return c;
}

void Integrator::reset(double t, const double* y) {
  model_.arm_all_events();
  t_ = t;
  std::copy(y, y + model_.size(), y_.begin());
  restart();
  g_end_.resize(model_.num_events());
  model_.events(t_, y_.data(), g_end_.data());
}

void Integrator::restart_here() {
  if (!g_end_.empty()) {
    std::vector<double>& g = g_now_;
    g.resize(g_end_.size());
    model_.events(t_, y_.data(), g.data());
    for (int e = 0; e < static_cast<int>(g.size()); ++e)
      if (g_end_[e] < 0 && g[e] >= 0) {
        events_.push_back({e, model_.event_name(e), t_});
        model_.disarm_event(e);
      }
  }
  restart();
}

// The one member list of save_state and load_state (archive/binary.hpp); the events' names come
// from the model.
template <class A>
void Integrator::state(A& a) {
  a.section("gas_integrator");
  std::string name = settings_.name;
  a.key("name").io(name);
  if (name != settings_.name) a.fail("written by the integrator " + name.substr(0, 40) + ", not " + settings_.name);
  a.key("t").io(t_).key("y").io(y_, model_.size());
  std::uint64_t n = events_.size();
  a.key("events").io(n);
  if (n > static_cast<std::uint64_t>(model_.num_events())) a.fail(std::to_string(n) + " events recorded");
  events_.resize(n);
  for (EventRecord& e : events_) {
    a.io(e.event).io(e.time);
    if (e.event < 0 || e.event >= model_.num_events()) a.fail("event index " + std::to_string(e.event));
    e.name = model_.event_name(e.event);
  }
  a.key("g_end").io(g_end_, model_.num_events());
  a.key("counters").io(steps_).io(rhs0_).io(jac0_);
}

void Integrator::save_state(archive::Writer& w) const {
  model_.save_state(w);
  const_cast<Integrator*>(this)->state(w);
  save_extra(w);
}

void Integrator::load_state(archive::Reader& r) {
  model_.load_state(r);
  state(r);
  load_extra(r);
  restart();
}

std::string Integrator::state_text() const {
  const GasState s = model_.evaluate(t_, y_.data());
  std::ostringstream o;
  o.precision(6);
  for (int j = 0; j < model_.num_compartments(); ++j)
    o << (j ? "; " : "") << model_.spec().compartments[j].name << ": P = " << s.P[j] << " Pa, T = " << s.T[j]
      << " K, m = " << s.m[j] << " kg, V = " << s.V[j] << " m^3";
  return o.str();
}

void Integrator::advance_to(double t_target) {
  int guard = 0;
  while (t_ < t_target) {
    const int e = step_toward(t_target);
    if (e >= 0) {
      events_.push_back({e, model_.event_name(e), t_});
      model_.disarm_event(e);
      restart();
      if (++guard > 10000) throw IntegrationFailure(settings_.name, t_, "events repeat without progress");
    }
    if (steps_ > settings_.max_steps)
      throw IntegrationFailure(settings_.name, t_, "more than " + std::to_string(settings_.max_steps) +
                                                       " steps (too much work); state " + state_text());
  }
  model_.events(t_, y_.data(), g_end_.data());
}

namespace {

// ------------------------------------------------------------------------------------------------
// GSL gsl_odeiv2

int gsl_rhs(double t, const double y[], double f[], void* p) {
  static_cast<GasModel*>(p)->rhs(t, y, f);
  for (int i = 0, n = static_cast<GasModel*>(p)->size(); i < n; ++i)
    if (!std::isfinite(f[i])) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

int gsl_jac(double t, const double y[], double* dfdy, double dfdt[], void* p) {
  static_cast<GasModel*>(p)->jacobian(t, y, dfdy, dfdt);
  return GSL_SUCCESS;
}

class GslIntegrator : public Integrator {
 public:
  GslIntegrator(GasModel& model, const IntegratorSettings& s) : Integrator(model, s) {
    const std::string& n = s.name;
    type_ = n == "rk2"     ? gsl_odeiv2_step_rk2
            : n == "rk4"   ? gsl_odeiv2_step_rk4
            : n == "rkf45" ? gsl_odeiv2_step_rkf45
            : n == "rkck"  ? gsl_odeiv2_step_rkck
            : n == "rk8pd" ? gsl_odeiv2_step_rk8pd
            : n == "msadams" ? gsl_odeiv2_step_msadams
                             : gsl_odeiv2_step_msbdf;
    if (s.fixed_step > 0 && (n == "msadams" || n == "msbdf"))
      throw std::invalid_argument("integrator.fixed_step: " + n + " is adaptive only");
    sys_ = {gsl_rhs, gsl_jac, static_cast<std::size_t>(model.size()), &model};
    driver_ = gsl_odeiv2_driver_alloc_y_new(&sys_, type_, s.fixed_step > 0 ? s.fixed_step : s.initial_step, s.atol,
                                            s.rtol);
    probe_ = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, model.size());
    g_old_.resize(model.num_events());
    g_new_.resize(model.num_events());
  }
  ~GslIntegrator() override {
    gsl_odeiv2_step_free(probe_);
    gsl_odeiv2_driver_free(driver_);
  }

 protected:
  void save_extra(archive::Writer& w) const override { w.put(driver_->h); }
  void load_extra(archive::Reader& r) override { r.key("gsl_step").get(driver_->h); }
  void restart() override {
    gsl_odeiv2_driver_reset(driver_);
    if (settings_.fixed_step > 0) driver_->h = settings_.fixed_step;
    model_.events(t_, y_.data(), g_old_.data());
  }

  int step_toward(double t_target) override {
    std::vector<double> y0 = y_;
    const double t0 = t_;
    int status;
    if (settings_.fixed_step > 0) {
      const double h = std::min(settings_.fixed_step, t_target - t_);
      status = gsl_odeiv2_evolve_apply_fixed_step(driver_->e, nullptr, driver_->s, &sys_, &t_, h, y_.data());
      if (t_target - t_ < 1e-12 * std::max(1.0, std::abs(t_target))) t_ = t_target;
    } else {
      status = gsl_odeiv2_evolve_apply(driver_->e, driver_->c, driver_->s, &sys_, &t_, t_target, &driver_->h,
                                       y_.data());
      // A trial step that leaves the physical domain (negative mass: non-finite right-hand side)
      // is retried with a smaller step; GSL restores t and y before returning GSL_EBADFUNC.
      for (int retry = 0; status == GSL_EBADFUNC && retry < 40; ++retry) {
        t_ = t0;
        y_ = y0;
        driver_->h *= 0.25;
        gsl_odeiv2_evolve_reset(driver_->e);
        status = gsl_odeiv2_evolve_apply(driver_->e, driver_->c, driver_->s, &sys_, &t_, t_target, &driver_->h,
                                         y_.data());
      }
    }
    if (status != GSL_SUCCESS) {
      t_ = t0;
      y_ = y0;
      throw IntegrationFailure(settings_.name, t0,
                               std::string(gsl_strerror(status)) + " (GSL status " + std::to_string(status) +
                                   "); state " + state_text());
    }
    ++steps_;
    if (g_old_.empty()) return -1;
    model_.events(t_, y_.data(), g_new_.data());
    // The earliest event that crossed zero upwards in this step.
    int first = -1;
    double t_first = t_;
    std::vector<double> y_first;
    for (int e = 0; e < static_cast<int>(g_old_.size()); ++e) {
      if (!(g_old_[e] < 0 && g_new_[e] >= 0)) continue;
      double lo = t0, hi = t_;
      std::vector<double> y_hi = y_, y_mid(y_.size());
      for (int it = 0; it < 200 && hi - lo > 1e-13 * std::max(1.0, std::abs(hi)); ++it) {
        const double mid = 0.5 * (lo + hi);
        probe(t0, y0, mid, y_mid);
        std::vector<double> g(g_old_.size());
        model_.events(mid, y_mid.data(), g.data());
        if (g[e] >= 0) {
          hi = mid;
          y_hi = y_mid;
        } else {
          lo = mid;
        }
      }
      if (first < 0 || hi < t_first) {
        first = e;
        t_first = hi;
        y_first = y_hi;
      }
    }
    if (first < 0) {
      g_old_ = g_new_;
      return -1;
    }
    t_ = t_first;
    y_ = y_first;
    return first;
  }

 private:
  // State at time t1 from (t0, y0) by rk8pd in a few sub-steps: an 8th-order dense output for
  // event location, whatever the integrator.
  void probe(double t0, const std::vector<double>& y0, double t1, std::vector<double>& y) {
    y = y0;
    std::vector<double> err(y.size());
    const int sub = 4;
    const double h = (t1 - t0) / sub;
    gsl_odeiv2_step_reset(probe_);
    double t = t0;
    for (int i = 0; i < sub; ++i) {
      gsl_odeiv2_step_apply(probe_, t, h, y.data(), err.data(), nullptr, nullptr, &sys_);
      t += h;
    }
  }

  const gsl_odeiv2_step_type* type_;
  gsl_odeiv2_system sys_;
  gsl_odeiv2_driver* driver_ = nullptr;
  gsl_odeiv2_step* probe_ = nullptr;
  std::vector<double> g_old_, g_new_;
};

// ------------------------------------------------------------------------------------------------
// SUNDIALS CVODE and ARKODE ERK

int sun_rhs(realtype t, N_Vector y, N_Vector ydot, void* p) {
  auto* m = static_cast<GasModel*>(p);
  m->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  const double* f = N_VGetArrayPointer(ydot);
  for (int i = 0; i < m->size(); ++i)
    if (!std::isfinite(f[i])) return 1;  // recoverable: the solver retries with a smaller step
  return 0;
}

int sun_jac(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* p, N_Vector, N_Vector, N_Vector) {
  auto* m = static_cast<GasModel*>(p);
  const int n = m->size();
  std::vector<double> jac(n * n);
  m->jacobian(t, N_VGetArrayPointer(y), jac.data(), nullptr);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) SM_ELEMENT_D(J, i, j) = jac[i * n + j];
  return 0;
}

// SUNDIALS' own messages are silenced: failures are reported by IntegrationFailure.
void sun_silent(int, const char*, const char*, char*, void*) {}

int sun_events(realtype t, N_Vector y, realtype* g, void* p) {
  static_cast<GasModel*>(p)->events(t, N_VGetArrayPointer(y), g);
  return 0;
}

class SundialsIntegrator : public Integrator {
 public:
  SundialsIntegrator(GasModel& model, const IntegratorSettings& s) : Integrator(model, s) {
    const int n = model.size();
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_vec_ = N_VNew_Serial(n, ctx_);
    erk_ = s.name == "arkode_erk";
    if (s.fixed_step > 0 && !erk_) throw std::invalid_argument("integrator.fixed_step: " + s.name + " is adaptive only");
    std::vector<int> dir(model.num_events(), 1);  // openings and deployments happen as g increases
    if (erk_) {
      mem_ = ERKStepCreate(sun_rhs, 0.0, y_vec_, ctx_);
      ERKStepSetUserData(mem_, &model);
      ERKStepSetErrHandlerFn(mem_, sun_silent, nullptr);
      ERKStepSStolerances(mem_, s.rtol, s.atol);
      ERKStepSetMaxNumSteps(mem_, s.max_steps);
      ERKStepSetInitStep(mem_, s.initial_step);
      if (s.fixed_step > 0) ERKStepSetFixedStep(mem_, s.fixed_step);
      if (model.num_events() > 0) {
        ERKStepRootInit(mem_, model.num_events(), sun_events);
        ERKStepSetRootDirection(mem_, dir.data());
        ERKStepSetNoInactiveRootWarn(mem_);
      }
    } else {
      mem_ = CVodeCreate(s.name == "cvode_adams" ? CV_ADAMS : CV_BDF, ctx_);
      CVodeInit(mem_, sun_rhs, 0.0, y_vec_);
      CVodeSetUserData(mem_, &model);
      CVodeSetErrHandlerFn(mem_, sun_silent, nullptr);
      CVodeSStolerances(mem_, s.rtol, s.atol);
      CVodeSetMaxNumSteps(mem_, s.max_steps);
      CVodeSetInitStep(mem_, s.initial_step);
      if (s.name == "cvode_adams") {  // non-stiff: fixed-point iteration, no Jacobian
        nls_ = SUNNonlinSol_FixedPoint(y_vec_, 0, ctx_);
        CVodeSetNonlinearSolver(mem_, nls_);
      } else {
        A_ = SUNDenseMatrix(n, n, ctx_);
        ls_ = SUNLinSol_Dense(y_vec_, A_, ctx_);
        CVodeSetLinearSolver(mem_, ls_, A_);
        CVodeSetJacFn(mem_, sun_jac);
      }
      if (model.num_events() > 0) {
        CVodeRootInit(mem_, model.num_events(), sun_events);
        CVodeSetRootDirection(mem_, dir.data());
        CVodeSetNoInactiveRootWarn(mem_);
      }
    }
  }
  ~SundialsIntegrator() override {
    if (erk_) ERKStepFree(&mem_);
    else CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (nls_) SUNNonlinSolFree(nls_);
    N_VDestroy(y_vec_);
    SUNContext_Free(&ctx_);
  }

 protected:
  void restart() override {
    std::copy(y_.begin(), y_.end(), N_VGetArrayPointer(y_vec_));
    if (erk_) {
      ERKStepReInit(mem_, sun_rhs, t_, y_vec_);
      if (settings_.fixed_step > 0) ERKStepSetFixedStep(mem_, settings_.fixed_step);
    } else {
      CVodeReInit(mem_, t_, y_vec_);
    }
    steps_base_ = steps_;
  }

  int step_toward(double t_target) override {
    double t = t_;
    int flag;
    long nsteps = 0;
    if (erk_) {
      ERKStepSetStopTime(mem_, t_target);
      flag = ERKStepEvolve(mem_, t_target, y_vec_, &t, ARK_NORMAL);
      ERKStepGetNumSteps(mem_, &nsteps);
    } else {
      CVodeSetStopTime(mem_, t_target);
      flag = CVode(mem_, t_target, y_vec_, &t, CV_NORMAL);
      CVodeGetNumSteps(mem_, &nsteps);
    }
    steps_ = steps_base_ + nsteps;
    if (flag < 0) {
      const char* name = erk_ ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
      std::string text = name ? name : "unknown";
      throw IntegrationFailure(settings_.name, t, text + " (flag " + std::to_string(flag) + "); state " + state_text());
    }
    t_ = t;
    std::copy(N_VGetArrayPointer(y_vec_), N_VGetArrayPointer(y_vec_) + y_.size(), y_.begin());
    const bool root = erk_ ? flag == ARK_ROOT_RETURN : flag == CV_ROOT_RETURN;
    if (!root) {
      if (std::abs(t_ - t_target) <= 1e-12 * std::max(1.0, std::abs(t_target))) t_ = t_target;
      return -1;
    }
    std::vector<int> info(model_.num_events());
    if (erk_) ERKStepGetRootInfo(mem_, info.data());
    else CVodeGetRootInfo(mem_, info.data());
    for (int e = 0; e < static_cast<int>(info.size()); ++e)
      if (info[e] != 0) return e;
    return -1;
  }

 private:
  SUNContext ctx_ = nullptr;
  N_Vector y_vec_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  bool erk_ = false;
  long steps_base_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> Integrator::create(GasModel& model, const IntegratorSettings& s) {
  const auto& names = integrator_names();
  if (std::find(names.begin(), names.end(), s.name) == names.end()) {
    std::string all;
    for (const auto& n : names) all += " " + n;
    throw std::invalid_argument("integrator.name: \"" + s.name + "\" is not an integrator (" + all.substr(1) + ")");
  }
  if (!(s.rtol > 0)) throw std::invalid_argument("integrator.rtol: must be > 0");
  if (!(s.atol > 0)) throw std::invalid_argument("integrator.atol: must be > 0");
  if (!(s.fixed_step >= 0)) throw std::invalid_argument("integrator.fixed_step: must be >= 0");
  std::unique_ptr<Integrator> p;
  if (s.name.rfind("cvode", 0) == 0 || s.name == "arkode_erk") p.reset(new SundialsIntegrator(model, s));
  else p.reset(new GslIntegrator(model, s));
  return p;
}

}  // namespace gas

#include <chrono>

namespace gas {

Trajectory integrate(GasModel& model, const IntegratorSettings& settings, const std::vector<double>& times,
                     const std::vector<double>* y0) {
  Trajectory tr;
  auto integ = Integrator::create(model, settings);
  const std::vector<double> y_init = y0 ? *y0 : model.initial_state();
  const auto w0 = std::chrono::steady_clock::now();
  integ->reset(times.front(), y_init.data());
  tr.t.push_back(times.front());
  tr.y.push_back(y_init);
  try {
    for (std::size_t i = 1; i < times.size(); ++i) {
      integ->advance_to(times[i]);
      tr.t.push_back(integ->time());
      tr.y.push_back(integ->state());
    }
  } catch (const IntegrationFailure& e) {
    tr.complete = false;
    tr.failure = e.what();
  }
  tr.events = integ->events();
  tr.counters = integ->counters();
  tr.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return tr;
}

}  // namespace gas

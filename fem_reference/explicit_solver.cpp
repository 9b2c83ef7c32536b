#include "fem_reference/explicit_solver.hpp"

#include "mechanics/steady_state.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace fem_reference {

ExplicitSolver::ExplicitSolver(const MembraneFE& model, std::vector<double> x0, double dt, double damping_alpha)
    : model_(model),
      cd_(model.lumped_masses(),
          static_cast<int>(x0.size()) == 3 * model.num_nodes()
              ? std::move(x0)
              : throw std::invalid_argument("ExplicitSolver: x0 has " + std::to_string(x0.size()) +
                                            " entries, expected " + std::to_string(3 * model.num_nodes())),
          dt, damping_alpha) {
  cd_.energy().initial_strain = model_.strain_energy(cd_.positions().data());
  cd_.energy().strain = cd_.energy().initial_strain;
}

int ExplicitSolver::add_pressure(const PressureLoad* load, double p) {
  loads_.emplace_back(load, p);
  return static_cast<int>(loads_.size()) - 1;
}

void ExplicitSolver::step(const std::function<void(const mechanics::StepView&)>* observer) {
  std::vector<double>& f_int = cd_.f_int();
  std::vector<double>& f_ext = cd_.f_ext();
  const double* x = cd_.positions().data();
  mechanics::parallel_fill(f_int.data(), static_cast<long>(f_int.size()), 0.0);
  mechanics::parallel_fill(f_ext.data(), static_cast<long>(f_ext.size()), 0.0);
  model_.add_internal_forces(x, f_int.data());
  for (const auto& [load, p] : loads_)
    if (p != 0) load->add_forces(p, x, f_ext.data());
  if (extra_) {
    std::vector<double>& f_extra = cd_.f_extra();
    std::fill(f_extra.begin(), f_extra.end(), 0.0);
    extra_(x, cd_.latest_velocity().data(), f_extra.data());  // v_{n-1/2}
  }
  cd_.update_velocities(static_cast<bool>(extra_));
  if (observer) {
    cd_.energy().strain = model_.strain_energy(x) + cd_.elastic_energy();
    (*observer)(cd_.view());
  }
  cd_.update_positions();
}

double ExplicitSolver::kinetic_energy(const std::vector<int>& nodes) const {
  const std::vector<double>& v = cd_.latest_velocity();
  const std::vector<double>& m = cd_.masses();
  double e2 = 0;
  for (int n : nodes)
    for (int i = 3 * n; i < 3 * n + 3; ++i)
      if (cd_.free_dof(i)) e2 += m[n] * v[i] * v[i];
  return 0.5 * e2;
}

double ExplicitSolver::max_speed() const {
  const std::vector<double>& v = cd_.latest_velocity();
  double v2 = 0;
  for (std::size_t i = 0; i < v.size(); i += 3) v2 = std::max(v2, v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
  return std::sqrt(v2);
}

RelaxationResult relax_to_steady(ExplicitSolver& s, const std::vector<double>& X, double alpha, double t_end,
                                 double tolerance) {
  const auto t0 = std::chrono::steady_clock::now();
  RelaxationResult r;
  r.status = "finished";
  mechanics::SteadyRule steady(tolerance, alpha);
  const long n_steps = std::lround(t_end / s.dt());
  for (long k = 0; k < n_steps; ++k) {
    s.step();
    if (!steady.due(s.steps_taken())) continue;
    const std::vector<double>& x = s.positions();
    double umax = 0;
    for (std::size_t i = 0; i < x.size(); i += 3) {
      const double dx = x[i] - X[i], dy = x[i + 1] - X[i + 1], dz = x[i + 2] - X[i + 2];
      umax = std::max(umax, dx * dx + dy * dy + dz * dz);
    }
    if (s.non_finite()) {
      r.status = "diverged";
      break;
    }
    if (steady.check(s.max_speed(), std::sqrt(umax))) {
      r.status = "steady";
      break;
    }
  }
  r.steps = s.steps_taken();
  r.time = s.time();
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace fem_reference

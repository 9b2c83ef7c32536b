#include "fem_reference/explicit_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace fem_reference {

ExplicitSolver::ExplicitSolver(const MembraneFE& model, std::vector<double> x0, double dt, double damping_alpha)
    : model_(model), x_(std::move(x0)), dt_(dt), alpha_(damping_alpha) {
  const int n = model.num_nodes();
  if (static_cast<int>(x_.size()) != 3 * n)
    throw std::invalid_argument("ExplicitSolver: x0 has " + std::to_string(x_.size()) + " entries, expected " +
                                std::to_string(3 * n));
  if (!(dt > 0)) throw std::invalid_argument("dt: must be > 0");
  if (!(damping_alpha >= 0)) throw std::invalid_argument("damping alpha: must be >= 0");
  const std::vector<double>& m = model.lumped_masses();
  inv_mass_.resize(3 * n);
  for (int i = 0; i < 3 * n; ++i) inv_mass_[i] = 1.0 / m[i / 3];
  v_.assign(3 * n, 0.0);
  f_.assign(3 * n, 0.0);
}

void ExplicitSolver::fix_dof(int node, int component) { inv_mass_.at(3 * node + component) = 0.0; }

void ExplicitSolver::add_node_mass(int node, double mass) {
  if (started_) throw std::logic_error("ExplicitSolver::add_node_mass: the run has started");
  if (!(mass >= 0)) throw std::invalid_argument("ExplicitSolver::add_node_mass: mass must be >= 0");
  for (int c = 0; c < 3; ++c) {
    double& im = inv_mass_.at(3 * node + c);
    if (im != 0) im = 1.0 / (1.0 / im + mass);
  }
}

void ExplicitSolver::add_pressure(const PressureLoad* load, double p) { loads_.emplace_back(load, p); }

void ExplicitSolver::step() {
  std::fill(f_.begin(), f_.end(), 0.0);
  model_.add_internal_forces(x_.data(), f_.data());
  for (const auto& [load, p] : loads_)
    if (p != 0) load->add_forces(p, x_.data(), f_.data());
  if (extra_) extra_(x_.data(), v_.data(), f_.data());
  const std::size_t ndof = x_.size();
  if (!started_ || restart_) {  // corrected Eq 12
    for (std::size_t i = 0; i < ndof; ++i) v_[i] = -0.5 * dt_ * f_[i] * inv_mass_[i];
    started_ = true;
    restart_ = false;
  }
  const double beta = 0.5 * alpha_ * dt_;
  const double keep = (1 - beta) / (1 + beta), gain = dt_ / (1 + beta);
  for (std::size_t i = 0; i < ndof; ++i) {
    const double im = inv_mass_[i];
    v_[i] = im == 0 ? 0.0 : keep * v_[i] + gain * f_[i] * im;  // Eq 11
    x_[i] += dt_ * v_[i];
  }
  if (!std::isfinite(x_[0]) || !std::isfinite(v_[ndof - 1])) non_finite_ = true;
  time_ += dt_;
  ++step_;
}

double ExplicitSolver::kinetic_energy(const std::vector<int>& nodes) const {
  double e2 = 0;
  for (int n : nodes)
    for (int i = 3 * n; i < 3 * n + 3; ++i)
      if (inv_mass_[i] != 0) e2 += v_[i] * v_[i] / inv_mass_[i];
  return 0.5 * e2;
}

double ExplicitSolver::max_speed() const {
  double v2 = 0;
  for (std::size_t i = 0; i < v_.size(); i += 3)
    v2 = std::max(v2, v_[i] * v_[i] + v_[i + 1] * v_[i + 1] + v_[i + 2] * v_[i + 2]);
  return std::sqrt(v2);
}

RelaxationResult relax_to_steady(ExplicitSolver& s, const std::vector<double>& X, double alpha, double t_end,
                                 double tolerance) {
  const auto t0 = std::chrono::steady_clock::now();
  RelaxationResult r;
  r.status = "finished";
  int checks = 0;
  const long n_steps = std::lround(t_end / s.dt());
  for (long k = 0; k < n_steps; ++k) {
    s.step();
    if (s.steps_taken() % 64 != 0) continue;
    const std::vector<double>& x = s.positions();
    double umax = 0, finite = 0;
    for (std::size_t i = 0; i < x.size(); i += 3) {
      const double dx = x[i] - X[i], dy = x[i + 1] - X[i + 1], dz = x[i + 2] - X[i + 2];
      umax = std::max(umax, dx * dx + dy * dy + dz * dz);
      finite += dx;
    }
    if (!std::isfinite(finite) || s.non_finite()) {
      r.status = "diverged";
      break;
    }
    checks = s.max_speed() * 2.0 / alpha < tolerance * std::sqrt(umax) ? checks + 1 : 0;
    if (checks >= 3) {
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

#include "springmass/simulation.hpp"

#include "springmass/pressure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace springmass {

double EnergyBook::relative_balance_error() const {
  const double scale = std::max({std::abs(external_work), initial_strain, kinetic + strain, 1e-300});
  return std::abs(balance_error()) / scale;
}

Simulation::Simulation(const geometry::Mesh& reference, const std::vector<geometry::Vec3>& initial,
                       const MembraneModel& model, double dt, double damping_alpha)
    : membrane_(reference, model), dt_(dt), alpha_(damping_alpha) {
  if (initial.size() != reference.positions.size())
    throw std::invalid_argument("initial configuration has a different node count than the reference");
  if (!(dt > 0)) throw std::invalid_argument("dt: must be > 0");
  if (!(damping_alpha >= 0)) throw std::invalid_argument("damping alpha: must be >= 0");
  const int n = reference.num_nodes();
  mass_ = lumped_masses(reference, model.material.density * model.material.thickness);
  inv_mass_.resize(3 * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) inv_mass_[3 * i + c] = 1.0 / mass_[i];
  x_.resize(3 * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) x_[3 * i + c] = initial[i][c];
  v_old_.assign(3 * n, 0.0);
  v_new_.assign(3 * n, 0.0);
  f_int_.assign(3 * n, 0.0);
  f_ext_.assign(3 * n, 0.0);
  f_extra_.assign(3 * n, 0.0);
  energy_.initial_strain = membrane_.strain_energy(x_.data());
  energy_.strain = energy_.initial_strain;
}

double Simulation::relative_residual() const {
  double r2 = 0, e2 = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (inv_mass_[i] == 0) continue;
    const double r = f_int_[i] + f_ext_[i] + f_extra_[i];
    r2 += r * r;
    e2 += f_ext_[i] * f_ext_[i];
  }
  return e2 > 0 ? std::sqrt(r2 / e2) : std::sqrt(r2);
}

double Simulation::kinetic_energy(const std::vector<int>& nodes) const {
  double e2 = 0;
  for (int n : nodes)
    for (int i = 3 * n; i < 3 * n + 3; ++i) e2 += mass_[n] * v_new_[i] * v_new_[i];
  return 0.5 * e2;
}

double region_volume(const PressureRegion& region, const double* x) {
  return enclosed_volume(region.triangles, region.lids, x);
}

void Simulation::fix_dof(int node, int component) { inv_mass_.at(3 * node + component) = 0.0; }

void Simulation::add_node_mass(int node, double mass) {
  if (started_) throw std::logic_error("add_node_mass: the simulation has started");
  if (!(mass >= 0)) throw std::invalid_argument("add_node_mass: mass must be >= 0");
  mass_.at(node) += mass;
  for (int c = 0; c < 3; ++c)
    if (inv_mass_[3 * node + c] != 0) inv_mass_[3 * node + c] = 1.0 / mass_[node];
}

int Simulation::add_pressure_region(PressureRegion region) {
  regions_.push_back(std::move(region));
  return static_cast<int>(regions_.size()) - 1;
}

void Simulation::compute_forces() {
  std::fill(f_int_.begin(), f_int_.end(), 0.0);
  std::fill(f_ext_.begin(), f_ext_.end(), 0.0);
  membrane_.add_internal_forces(x_.data(), f_int_.data());
  for (const PressureRegion& r : regions_)
    if (r.gauge_pressure != 0) {
      add_pressure_forces(r.triangles, r.gauge_pressure, x_.data(), f_ext_.data());
      add_lid_pressure_forces(r.lids, r.gauge_pressure, x_.data(), f_ext_.data());
    }
  if (extra_) {
    std::fill(f_extra_.begin(), f_extra_.end(), 0.0);
    extra_(x_.data(), v_old_.data(), f_extra_.data());
  }
}

void Simulation::step(const std::function<void(const StepView&)>* observer) {
  compute_forces();
  const std::size_t ndof = x_.size();
  if (!started_ || restart_) {  // corrected Eq 12: v_{-1/2} = -dt/2 F_0/m
    for (std::size_t i = 0; i < ndof; ++i)
      v_old_[i] = -0.5 * dt_ * (f_int_[i] + f_ext_[i] + (extra_ ? f_extra_[i] : 0.0)) * inv_mass_[i];
    started_ = true;
    restart_ = false;
  }
  const double beta = 0.5 * alpha_ * dt_;
  const double keep = (1 - beta) / (1 + beta), gain = dt_ / (1 + beta);
  double kinetic2 = 0, kinetic2_balance = 0, power_ext = 0, power_extra = 0;  // 2 KE_n, F_ext . v_n, F_extra . v_n
  const bool extra = static_cast<bool>(extra_);
  for (std::size_t i = 0; i < ndof; ++i) {
    const double im = inv_mass_[i];
    const double fe = extra ? f_extra_[i] : 0.0;
    const double vn = keep * v_old_[i] + gain * (f_int_[i] + f_ext_[i] + fe) * im;  // Eq 11
    v_new_[i] = im == 0 ? 0.0 : vn;
    const double vmid = 0.5 * (v_old_[i] + v_new_[i]);
    kinetic2 += mass_[i / 3] * vmid * vmid;
    kinetic2_balance += mass_[i / 3] * v_old_[i] * v_new_[i];
    power_ext += f_ext_[i] * vmid;
    power_extra += fe * vmid;
  }
  energy_.kinetic = 0.5 * kinetic2;
  energy_.kinetic_balance = 0.5 * kinetic2_balance;
  energy_.damping_dissipation += alpha_ * kinetic2 * dt_;  // c v_n . v_n dt with c = alpha m
  energy_.external_work += power_ext * dt_;
  energy_.contact_work += power_extra * dt_;
  if (!std::isfinite(kinetic2)) non_finite_ = true;
  if (observer) {
    energy_.strain = membrane_.strain_energy(x_.data());
    StepView view;
    view.time = time_;
    view.step = step_;
    view.x = x_.data();
    view.v_prev_half = v_old_.data();
    view.v_next_half = v_new_.data();
    view.dt = dt_;
    (*observer)(view);
  }
  for (std::size_t i = 0; i < ndof; ++i) x_[i] += dt_ * v_new_[i];
  std::swap(v_old_, v_new_);
  time_ += dt_;
  ++step_;
}

}  // namespace springmass

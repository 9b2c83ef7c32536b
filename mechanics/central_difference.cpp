#include "mechanics/central_difference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mechanics {

double EnergyBook::relative_balance_error(double floor) const {
  const double scale = std::max({std::abs(external_work), std::abs(contact_work), damping_dissipation, initial_strain,
                                 kinetic + strain, peak_energy, floor, 1e-300});
  return std::abs(balance_error()) / scale;
}

void book_step(EnergyBook& book, const StepSums& s, double dt, double alpha) {
  book.kinetic = 0.5 * s.kinetic2;
  book.kinetic_balance = 0.5 * s.kinetic2_balance;
  book.damping_dissipation += alpha * s.kinetic2 * dt;  // c v_n . v_n dt with c = alpha m
  book.external_work += s.power_ext * dt;
  book.contact_work += s.power_extra * dt;
  book.peak_energy = std::max(book.peak_energy, book.kinetic + book.strain);  // strain as last evaluated
}

CentralDifference::CentralDifference(std::vector<double> masses, std::vector<double> x0, double dt, double alpha)
    : mass_(std::move(masses)), x_(std::move(x0)), dt_(dt), alpha_(alpha) {
  if (x_.size() != 3 * mass_.size())
    throw std::invalid_argument("CentralDifference: " + std::to_string(x_.size()) + " position entries for " +
                                std::to_string(mass_.size()) + " nodes");
  if (!(dt > 0)) throw std::invalid_argument("dt: must be > 0");
  if (!(alpha >= 0)) throw std::invalid_argument("damping alpha: must be >= 0");
  const std::size_t n = mass_.size();
  inv_mass_.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) inv_mass_[3 * i + c] = 1.0 / mass_[i];
  v_old_.assign(3 * n, 0.0);
  v_new_.assign(3 * n, 0.0);
  f_int_.assign(3 * n, 0.0);
  f_ext_.assign(3 * n, 0.0);
  f_extra_.assign(3 * n, 0.0);
}

void CentralDifference::fix_dof(int node, int component) { inv_mass_.at(3 * node + component) = 0.0; }

void CentralDifference::add_node_mass(int node, double mass) {
  if (started_) throw std::logic_error("add_node_mass: the run has started");
  if (!(mass >= 0)) throw std::invalid_argument("add_node_mass: mass must be >= 0");
  mass_.at(node) += mass;
  for (int c = 0; c < 3; ++c)
    if (inv_mass_[3 * node + c] != 0) inv_mass_[3 * node + c] = 1.0 / mass_[node];
}

void CentralDifference::update_velocities(bool use_extra) {
  const bool start = !started_ || restart_;
  const StepSums s = central_difference_velocities(
      x_.size(), f_int_.data(), f_ext_.data(), use_extra ? f_extra_.data() : nullptr, inv_mass_.data(),
      [this](std::size_t i) { return mass_[i / 3]; }, v_old_.data(), v_new_.data(), dt_, alpha_, start);
  started_ = true;
  restart_ = false;
  book_step(energy_, s, dt_, alpha_);
  if (!std::isfinite(s.kinetic2)) non_finite_ = true;  // a sum over every dof: any NaN or inf shows
}

StepView CentralDifference::view() const {
  StepView v;
  v.time = time_;
  v.step = step_;
  v.x = x_.data();
  v.v_prev_half = v_old_.data();
  v.v_next_half = v_new_.data();
  v.dt = dt_;
  return v;
}

void CentralDifference::update_positions() {
  for (std::size_t i = 0; i < x_.size(); ++i) x_[i] += dt_ * v_new_[i];
  std::swap(v_old_, v_new_);
  time_ += dt_;
  ++step_;
}

double CentralDifference::relative_residual() const {
  double r2 = 0, e2 = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (inv_mass_[i] == 0) continue;
    const double r = f_int_[i] + f_ext_[i] + f_extra_[i];
    r2 += r * r;
    e2 += f_ext_[i] * f_ext_[i];
  }
  return e2 > 0 ? std::sqrt(r2 / e2) : std::sqrt(r2);
}

}  // namespace mechanics

#include "mechanics/central_difference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mechanics {

double EnergyBook::relative_balance_error(double floor) const {
  const double scale = std::max({std::abs(external_work), std::abs(contact_work), damping_dissipation,
                                 kinetic_damping_dissipation, initial_strain, kinetic + strain, peak_energy, floor, 1e-300});
  return std::abs(balance_error()) / scale;
}

// m (v_{n+1/2} - v_{n-1/2}) = dt (F_n - alpha m v_n) dotted with v_{n+1/2} and summed with the
// same at n+1 gives K_b(n+1) - K_b(n) = 1/2 dt (F_n + F_{n+1}) . v_{n+1/2} - (damping alike): the
// trapezoid works make the balance an identity of the scheme (papers/derivations.md §3b).
void book_step(EnergyBook& book, const StepSums& s, double dt, double alpha, bool first, bool restart) {
  book.kinetic = 0.5 * s.kinetic2;
  book.kinetic_balance = 0.5 * s.kinetic2_balance;
  if (first) {
    book.initial_kinetic_balance = book.kinetic_balance;
  } else if (restart) {
    book.external_work += 2 * book.carry_external;
    book.contact_work += 2 * book.carry_contact;
    book.damping_dissipation += 2 * book.carry_damping;
  } else {
    book.external_work += book.carry_external + 0.5 * dt * s.ext_old;
    book.contact_work += book.carry_contact + 0.5 * dt * s.extra_old;
    book.damping_dissipation += book.carry_damping + 0.5 * dt * alpha * s.damping_old;
  }
  book.carry_external = 0.5 * dt * s.ext_new;
  book.carry_contact = 0.5 * dt * s.extra_new;
  book.carry_damping = 0.5 * dt * alpha * s.damping_new;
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

void CentralDifference::set_body_force(const std::vector<double>& f) {
  if (!f.empty() && f.size() != x_.size())
    throw std::invalid_argument("set_body_force: " + std::to_string(f.size()) + " entries for " +
                                std::to_string(x_.size()) + " dofs");
  f_body_.assign(f.begin(), f.end());
}

void CentralDifference::set_elastic_forces(ElasticForces fn) {
  if (started_) throw std::logic_error("set_elastic_forces: the run has started");
  energy_.initial_strain -= elastic_energy_;
  energy_.strain -= elastic_energy_;
  elastic_ = std::move(fn);
  std::vector<double> scratch(x_.size(), 0.0);
  elastic_energy_ = elastic_ ? elastic_(x_.data(), scratch.data()) : 0.0;
  energy_.initial_strain += elastic_energy_;
  energy_.strain += elastic_energy_;
}

void CentralDifference::update_velocities(bool use_extra) {
  if (elastic_) elastic_energy_ = elastic_(x_.data(), f_int_.data());
  if (!f_body_.empty()) {
    double* fe = f_ext_.data();
    const double* fb = f_body_.data();
    parallel_blocks(static_cast<long>(f_body_.size()), 8 * kBlock, [&](long b, long e) {
      for (long i = b; i < e; ++i) fe[i] += fb[i];
    });
  }
  const bool start = !started_ || restart_, first = !started_, restarting = started_ && restart_;
  const auto mass_of_dof = [this](std::size_t i) { return mass_[i / 3]; };
  const double* f_extra = use_extra ? f_extra_.data() : nullptr;
  // Kinetic damping: the step as it would have been without the restart. Its halves over the
  // step x_{n-1} -> x_n (the works with v_{n-1/2}) are booked as for any step; the balance kinetic
  // energy the restart takes away is booked as kinetic_damping_dissipation. The balance stays an
  // identity of the scheme across restarts.
  StepSums unrestarted;
  if (restarting) {
    v_unrestarted_.resize(v_new_.size());
    unrestarted = central_difference_velocities(x_.size(), f_int_.data(), f_ext_.data(), f_extra, inv_mass_.data(),
                                                mass_of_dof, v_old_.data(), v_unrestarted_.data(), dt_, alpha_, false);
  }
  StepSums s = central_difference_velocities(x_.size(), f_int_.data(), f_ext_.data(), f_extra, inv_mass_.data(),
                                             mass_of_dof, v_old_.data(), v_new_.data(), dt_, alpha_, start);
  if (filter_) apply_filter(s, use_extra);
  started_ = true;
  restart_ = false;
  if (restarting) {
    StepSums booked = s;
    booked.ext_old = unrestarted.ext_old;
    booked.extra_old = unrestarted.extra_old;
    booked.damping_old = unrestarted.damping_old;
    book_step(energy_, booked, dt_, alpha_, false, false);
    energy_.kinetic_damping_dissipation += 0.5 * (unrestarted.kinetic2_balance - s.kinetic2_balance);
  } else {
    book_step(energy_, s, dt_, alpha_, first, first);
  }
  if (!std::isfinite(s.kinetic2)) non_finite_ = true;  // a sum over every dof: any NaN or inf shows
}

// The filter's change dv of v_{n+1/2} on a dof is the extra force f = m dv / gain of this step
// (v_{n+1/2} = keep v_{n-1/2} + gain (F + f) / m, gain = dt / (1 + alpha dt / 2)): its
// contributions to the step sums are redone for the changed dofs only.
void CentralDifference::apply_filter(StepSums& s, bool use_extra) {
  v_unfiltered_ = v_new_;
  filter_(x_.data(), v_new_.data(), dt_);
  const double gain = dt_ / (1 + 0.5 * alpha_ * dt_);
  for (std::size_t i = 0; i < v_new_.size(); ++i) {
    const double vn = v_unfiltered_[i], vf = v_new_[i];
    if (vf == vn) continue;
    if (inv_mass_[i] == 0) {  // a held dof stays held
      v_new_[i] = vn;
      continue;
    }
    const double m = mass_[i / 3], vo = v_old_[i];
    const double f = m * (vf - vn) / gain, fe = use_extra ? f_extra_[i] : 0.0;
    const double mid = 0.5 * (vo + vn), midf = 0.5 * (vo + vf);
    s.kinetic2 += m * (midf * midf - mid * mid);
    s.kinetic2_balance += m * vo * (vf - vn);
    s.ext_new += f_ext_[i] * (vf - vn);
    s.extra_old += f * vo;
    s.extra_new += (fe + f) * vf - fe * vn;
    s.damping_old += m * (midf - mid) * vo;
    s.damping_new += m * (midf * vf - mid * vn);
    if (use_extra) f_extra_[i] = fe + f;  // seen by relative_residual
  }
}

// The one member list of save_state and load_state (archive/binary.hpp).
template <class A>
void CentralDifference::state(A& a) {
  a.section("central_difference");
  const long long ndof = static_cast<long long>(x_.size());
  a.key("mass").io(mass_, ndof / 3).key("inv_mass").io(inv_mass_, ndof).key("x").io(x_, ndof);
  a.key("v_old").io(v_old_, ndof).key("v_new").io(v_new_, ndof);
  a.key("f_int").io(f_int_, ndof).key("f_ext").io(f_ext_, ndof).key("f_extra").io(f_extra_, ndof);
  a.key("f_body").io(f_body_);
  a.key("scalars").io(elastic_energy_).io(time_).io(step_).io(started_).io(restart_).io(non_finite_);
  a.key("energy").io(energy_);
}

void CentralDifference::save_state(archive::Writer& w) const { const_cast<CentralDifference*>(this)->state(w); }

void CentralDifference::load_state(archive::Reader& r) {
  state(r);
  if (!f_body_.empty() && f_body_.size() != x_.size()) r.fail(std::to_string(f_body_.size()) + " body-force entries");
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
  double* x = x_.data();
  const double* v = v_new_.data();
  const double dt = dt_;
  parallel_blocks(static_cast<long>(x_.size()), 8 * kBlock, [&](long b, long e) {
    for (long i = b; i < e; ++i) x[i] += dt * v[i];
  });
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

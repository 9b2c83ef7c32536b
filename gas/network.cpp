#include "gas/network.hpp"

#include "errors/parameter_error.hpp"

#include "gas/orifice.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace gas {

namespace {

inline double value_of(double x) { return x; }
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& x) { return x.value(); }

// A constant of the scalar type S (for AD: zero derivatives of the right length).
inline double constant(double v, double) { return v; }
template <class D>
Eigen::AutoDiffScalar<D> constant(double v, const Eigen::AutoDiffScalar<D>& like) {
  return Eigen::AutoDiffScalar<D>(v, D::Zero(like.derivatives().size()));
}

template <class S>
S smax(const S& a, double b) {
  return a > b ? a : constant(b, a);
}

[[noreturn]] void bad(const std::string& key, const std::string& problem) {
  throw errors::ParameterError(key, problem);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double schedule_value(const std::vector<std::pair<double, double>>& s, double t) {
  if (s.empty()) return 0;
  if (t <= s.front().first) return s.front().second;
  if (t >= s.back().first) return s.back().second;
  auto it = std::upper_bound(s.begin(), s.end(), t, [](double x, const auto& p) { return x < p.first; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  return a.second + (b.second - a.second) * (t - a.first) / (b.first - a.first);
}

double schedule_slope(const std::vector<std::pair<double, double>>& s, double t) {
  if (s.size() < 2 || t < s.front().first || t >= s.back().first) return 0;
  auto it = std::upper_bound(s.begin(), s.end(), t, [](double x, const auto& p) { return x < p.first; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  return (b.second - a.second) / (b.first - a.first);
}

void validate(const NetworkSpec& net) {
  if (!(net.gas.k > 1)) bad("gas.k", "must be > 1, got " + num(net.gas.k));
  if (!(net.gas.R > 0)) bad("gas.R", "must be > 0, got " + num(net.gas.R));
  if (!(net.ambient_pressure >= 0)) bad("ambient_pressure", "must be >= 0, got " + num(net.ambient_pressure));
  if (!(net.ambient_temperature > 0)) bad("ambient_temperature", "must be > 0, got " + num(net.ambient_temperature));
  if (net.compartments.size() > static_cast<std::size_t>(max_compartments))
    bad("compartments", std::to_string(net.compartments.size()) + " given, at most " + std::to_string(max_compartments) +
                            " are supported");
  const int n = static_cast<int>(net.compartments.size());
  if (n == 0) bad("compartments", "at least one compartment is required");
  for (int j = 0; j < n; ++j) {
    const auto& c = net.compartments[j];
    const std::string key = "compartments[" + std::to_string(j) + "]";
    if (!(c.initial_temperature > 0)) bad(key + ".initial_temperature", "must be > 0, got " + num(c.initial_temperature));
    switch (c.mode) {
      case VolumeMode::rigid:
      case VolumeMode::structure:
        if (!(c.volume > 0)) bad(key + ".volume", "must be > 0, got " + num(c.volume));
        if (!(c.initial_pressure > 0)) bad(key + ".initial_pressure", "must be > 0, got " + num(c.initial_pressure));
        break;
      case VolumeMode::prescribed:
        if (c.volume_schedule.empty()) bad(key + ".volume_schedule", "is required for a prescribed volume");
        for (std::size_t i = 0; i < c.volume_schedule.size(); ++i) {
          if (!(c.volume_schedule[i].second > 0)) bad(key + ".volume_schedule", "volumes must be > 0");
          if (i && !(c.volume_schedule[i].first > c.volume_schedule[i - 1].first))
            bad(key + ".volume_schedule", "times must increase");
        }
        if (!(c.initial_pressure > 0)) bad(key + ".initial_pressure", "must be > 0, got " + num(c.initial_pressure));
        break;
      case VolumeMode::closure:
        if (!(c.deployed_volume > 0)) bad(key + ".deployed_volume", "must be > 0, got " + num(c.deployed_volume));
        if (!(c.volume > 0 && c.volume < c.deployed_volume))
          bad(key + ".volume", "the initial (folded) volume must be in (0, deployed_volume), got " + num(c.volume));
        if (c.closure_upstream < -1 || c.closure_upstream >= n || c.closure_upstream == j)
          bad(key + ".closure_upstream", "must name another compartment or the supply");
        if (c.closure_upstream == -1 && net.supply.kind != SupplySpec::Kind::reservoir)
          bad(key + ".closure_upstream", "the closure needs an upstream pressure: a reservoir supply or a compartment");
        break;
    }
  }
  // Closure upstream chains must end at the supply or a non-closure compartment: following them
  // from any compartment, n steps without an end is a cycle.
  for (int j = 0; j < n; ++j) {
    int k = j;
    for (int hops = 0; k >= 0 && net.compartments[k].mode == VolumeMode::closure; ++hops) {
      if (hops > n)
        bad("compartments[" + std::to_string(j) + "].closure_upstream", "the closure upstream references form a cycle");
      k = net.compartments[k].closure_upstream;
    }
  }
  for (std::size_t i = 0; i < net.connections.size(); ++i) {
    const auto& c = net.connections[i];
    const std::string key = "connections[" + std::to_string(i) + "]";
    if (c.a < 0 || c.a >= n || c.b < 0 || c.b >= n || c.a == c.b) bad(key, "must join two different compartments");
    if (!(c.area >= 0)) bad(key + ".area", "must be >= 0, got " + num(c.area));
    if (!(c.discharge > 0 && c.discharge <= 1)) bad(key + ".discharge_coefficient", "must be in (0, 1], got " + num(c.discharge));
    if (c.velcro) {
      if (!(c.ratio >= 0 && c.ratio < 1)) bad(key + ".opening.ratio", "must be in [0, 1), got " + num(c.ratio));
      const int o = c.opened_by < 0 ? c.a : c.opened_by;
      if (o >= n) bad(key + ".opening.compartment", "unknown compartment");
      if (!(net.compartments[o].deployed_volume > 0))
        bad(key + ".opening", "the opening compartment needs a deployed_volume (V*)");
    }
  }
  const auto& s = net.supply;
  if (s.kind != SupplySpec::Kind::none) {
    if (s.into < 0 || s.into >= n) bad("supply.into", "must name a compartment");
    if (!(s.temperature > 0)) bad("supply.temperature", "must be > 0, got " + num(s.temperature));
  }
  if (s.kind == SupplySpec::Kind::reservoir) {
    if (!(s.area > 0)) bad("supply.area", "must be > 0, got " + num(s.area));
    if (!(s.discharge > 0 && s.discharge <= 1)) bad("supply.discharge_coefficient", "must be in (0, 1], got " + num(s.discharge));
    if (!(s.pressure > 0)) bad("supply.pressure", "must be > 0, got " + num(s.pressure));
    if (s.pressure <= net.ambient_pressure && net.vents.empty())
      bad("supply.pressure", num(s.pressure) + " Pa is not above the ambient pressure " + num(net.ambient_pressure) +
                                 " Pa and nothing vents: the supply cannot inflate anything");
  }
  if (s.kind == SupplySpec::Kind::mass_flow) {
    if (s.schedule.empty()) bad("supply.schedule", "is required for a mass-flow supply");
    for (std::size_t i = 0; i < s.schedule.size(); ++i) {
      if (!(s.schedule[i].second >= 0)) bad("supply.schedule", "mass flows must be >= 0");
      if (i && !(s.schedule[i].first > s.schedule[i - 1].first)) bad("supply.schedule", "times must increase");
    }
  }
  for (std::size_t i = 0; i < net.vents.size(); ++i) {
    const auto& v = net.vents[i];
    const std::string key = "vents[" + std::to_string(i) + "]";
    if (v.from < 0 || v.from >= n) bad(key + ".from", "must name a compartment");
    if (!(v.area >= 0)) bad(key + ".area", "must be >= 0, got " + num(v.area));
    if (!(v.discharge > 0 && v.discharge <= 1)) bad(key + ".discharge_coefficient", "must be in (0, 1]");
  }
}

GasModel::GasModel(NetworkSpec spec) : spec_(std::move(spec)) {
  validate(spec_);
  n_ = static_cast<int>(spec_.compartments.size());
  // Closure compartments after their upstream (a chain or tree; cycles are invalid).
  std::vector<int> state(n_, 0);
  std::function<void(int)> visit = [&](int j) {
    if (state[j] == 2) return;
    if (state[j] == 1) throw errors::ParameterError("compartments", "the closure upstream references form a cycle");
    state[j] = 1;
    const auto& c = spec_.compartments[j];
    if (c.mode == VolumeMode::closure && c.closure_upstream >= 0) visit(c.closure_upstream);
    state[j] = 2;
    order_.push_back(j);
  };
  for (int j = 0; j < n_; ++j) visit(j);

  double p_ref = std::max({spec_.ambient_pressure, spec_.supply.pressure, 1.0});
  for (const auto& c : spec_.compartments) p_ref = std::max(p_ref, c.initial_pressure);
  m_ref_.resize(n_);
  u_ref_.resize(n_);
  for (int j = 0; j < n_; ++j) {
    const auto& c = spec_.compartments[j];
    double v_ref = c.deployed_volume > 0 ? c.deployed_volume : c.volume;
    for (const auto& p : c.volume_schedule) v_ref = std::max(v_ref, p.second);
    const double t_ref = c.initial_temperature;
    m_ref_[j] = p_ref * v_ref / (spec_.gas.R * t_ref);
    u_ref_[j] = m_ref_[j] * spec_.gas.cv() * t_ref;
  }
  struct_v_.resize(n_);
  struct_vdot_.assign(n_, 0.0);
  for (int j = 0; j < n_; ++j) struct_v_[j] = spec_.compartments[j].volume;
  for (std::size_t i = 0; i < spec_.connections.size(); ++i)
    if (spec_.connections[i].velcro) event_kind_.push_back({0, static_cast<int>(i)});
  for (int j = 0; j < n_; ++j)
    if (spec_.compartments[j].mode == VolumeMode::closure) event_kind_.push_back({1, j});
  armed_.assign(event_kind_.size(), 1);
}

std::vector<double> GasModel::initial_state() const {
  std::vector<double> y(2 * n_);
  std::vector<double> p0(n_);
  const auto& g = spec_.gas;
  for (int j : order_) {
    const auto& c = spec_.compartments[j];
    double p = c.initial_pressure, v = c.volume;
    if (c.mode == VolumeMode::prescribed) v = schedule_value(c.volume_schedule, 0.0);
    if (c.mode == VolumeMode::closure) {  // Eq 22 at the folded volume
      const double pi = c.closure_upstream < 0 ? spec_.supply.pressure : p0[c.closure_upstream];
      p = spec_.ambient_pressure + std::max(pi - spec_.ambient_pressure, 0.0) * v / c.deployed_volume;
      if (p <= 0) p = 1e-9 * std::max(pi, 1.0);  // vacuum ambient: a trace of gas
    }
    p0[j] = p;
    const double m = p * v / (g.R * c.initial_temperature);
    y[2 * j] = m / m_ref_[j];
    y[2 * j + 1] = m * g.cv() * c.initial_temperature / u_ref_[j];
  }
  return y;
}

// The one member list of save_state and load_state (archive/binary.hpp).
template <class A>
void GasModel::state(A& a) {
  a.section("gas_model");
  a.key("armed").io(armed_, static_cast<long long>(event_kind_.size()));
  a.key("structure_volume").io(struct_v_, n_).key("structure_volume_rate").io(struct_vdot_, n_);
  a.key("counters").io(rhs_evaluations).io(jacobian_evaluations);
}

void GasModel::save_state(archive::Writer& w) const { const_cast<GasModel*>(this)->state(w); }
void GasModel::load_state(archive::Reader& r) { state(r); }

void GasModel::set_structure_volume(int j, double volume, double volume_rate) {
  struct_v_.at(j) = volume;
  struct_vdot_.at(j) = volume_rate;
}

template <class S>
void GasModel::volumes(double t, const S* m, const S* U, S* P, S* V, bool* rigid_now) const {
  (void)m;
  const double k = spec_.gas.k, pa = spec_.ambient_pressure;
  for (int j : order_) {
    const auto& c = spec_.compartments[j];
    rigid_now[j] = false;
    const S E = (k - 1) * U[j];  // P V
    switch (c.mode) {
      case VolumeMode::rigid: V[j] = constant(c.volume, E); break;
      case VolumeMode::prescribed: V[j] = constant(schedule_value(c.volume_schedule, t), E); break;
      case VolumeMode::structure: V[j] = constant(struct_v_[j], E); break;
      case VolumeMode::closure: {
        const S pi = c.closure_upstream < 0 ? constant(spec_.supply.pressure, E) : P[c.closure_upstream];
        const S dp = smax(S(pi - pa), 0.0);
        using std::sqrt;
        const S p = 0.5 * (pa + sqrt(pa * pa + 4.0 * dp * E / c.deployed_volume));  // Eq 22 with P V = E
        if (E / p >= c.deployed_volume) {  // fully deployed: rigid at V*
          V[j] = constant(c.deployed_volume, E);
          P[j] = E / c.deployed_volume;
          rigid_now[j] = true;
        } else {
          V[j] = E / p;
          P[j] = p;
        }
        continue;
      }
    }
    P[j] = E / V[j];
  }
}

template <class S>
void GasModel::rhs_impl(double t, const S* y, S* dydt, const S* time, GasState* diag) const {
  constexpr int max_n = max_compartments;  // validate() refuses more
  if (n_ > max_n) throw errors::ParameterError("compartments", "at most 64 are supported");
  const auto& g = spec_.gas;
  const double k = g.k, cp = g.cp(), cv = g.cv(), pa = spec_.ambient_pressure;
  S m[max_n], U[max_n], T[max_n], P[max_n], V[max_n], mdot[max_n], H[max_n], Vdot[max_n], Pdot[max_n];
  bool rigid_now[max_n];
  for (int j = 0; j < n_; ++j) {
    m[j] = y[2 * j] * m_ref_[j];
    U[j] = y[2 * j + 1] * u_ref_[j];
    T[j] = U[j] / (m[j] * cv);
    mdot[j] = 0 * m[j];
    H[j] = 0 * m[j];
  }
  volumes(t, m, U, P, V, rigid_now);
  for (std::size_t ci = 0; ci < spec_.connections.size(); ++ci) {
    const ConnectionSpec& c = spec_.connections[ci];
    S open = constant(1.0, m[0]);
    if (c.velcro) {  // Eq 18 (corrected): a linear ramp between r V* and V*
      const int o = c.opened_by < 0 ? c.a : c.opened_by;
      const S frac = (V[o] / spec_.compartments[o].deployed_volume - c.ratio) / (1 - c.ratio);
      open = frac <= 0 ? constant(0.0, frac) : (frac >= 1 ? constant(1.0, frac) : frac);
    }
    const S flow = open * orifice_flow(P[c.a], T[c.a], P[c.b], T[c.b], c.discharge * c.area, g);
    if (diag) {
      diag->connection_area.push_back(value_of(open) * c.area);
      diag->connection_flow.push_back(value_of(flow));
    }
    const S t_up = flow >= 0 ? T[c.a] : T[c.b];
    mdot[c.a] -= flow;
    mdot[c.b] += flow;
    H[c.a] -= cp * t_up * flow;
    H[c.b] += cp * t_up * flow;
  }
  const auto& s = spec_.supply;
  const S tt = time ? *time : constant(t, m[0]);
  if (s.kind == SupplySpec::Kind::reservoir) {
    const int j = s.into;
    const S flow = orifice_flow(constant(s.pressure, m[0]), constant(s.temperature, m[0]), P[j], T[j],
                                s.discharge * s.area, g);
    const S t_up = flow >= 0 ? constant(s.temperature, m[0]) : T[j];
    mdot[j] += flow;
    H[j] += cp * t_up * flow;
    if (diag) diag->supply_flow = value_of(flow);
  } else if (s.kind == SupplySpec::Kind::mass_flow) {
    const int j = s.into;
    const S flow = schedule_value(s.schedule, t) + schedule_slope(s.schedule, t) * (tt - t);
    if (diag) diag->supply_flow = value_of(flow);
    mdot[j] += flow;
    H[j] += cp * s.temperature * flow;
  }
  for (const VentSpec& v : spec_.vents) {
    const int j = v.from;
    const S flow = orifice_flow(P[j], T[j], constant(pa, m[0]), constant(spec_.ambient_temperature, m[0]),
                                v.discharge * v.area, g);
    const S t_up = flow >= 0 ? T[j] : constant(spec_.ambient_temperature, m[0]);
    if (diag) diag->vent_flow.push_back(value_of(flow));
    mdot[j] -= flow;
    H[j] -= cp * t_up * flow;
  }
  for (int j : order_) {
    const auto& c = spec_.compartments[j];
    switch (c.mode) {
      case VolumeMode::rigid: Vdot[j] = 0 * m[j]; break;
      case VolumeMode::prescribed:
        Vdot[j] = constant(schedule_slope(c.volume_schedule, t), m[j]);
        if (time) V[j] = V[j] + schedule_slope(c.volume_schedule, t) * (tt - t);
        break;
      case VolumeMode::structure: Vdot[j] = constant(struct_vdot_[j], m[j]); break;
      case VolumeMode::closure: {
        if (rigid_now[j]) {
          Vdot[j] = 0 * m[j];
          break;
        }
        const bool from_supply = c.closure_upstream < 0;
        const S pi = from_supply ? constant(s.pressure, m[j]) : P[c.closure_upstream];
        const S pidot = from_supply ? constant(0.0, m[j]) : Pdot[c.closure_upstream];
        const S dp = smax(S(pi - pa), 0.0);
        const double vs = c.deployed_volume;
        // Eq 23 with the differentiated gas law: Pdot V + k P Vdot = (k-1) H (papers/derivations.md §8)
        Vdot[j] = ((k - 1) * H[j] - (dp > 0 ? pidot : constant(0.0, pidot)) * V[j] * V[j] / vs) / (dp * V[j] / vs + k * P[j]);
        break;
      }
    }
    const S udot = H[j] - P[j] * Vdot[j];  // Eq 19
    if (c.mode == VolumeMode::closure && !rigid_now[j]) {
      const bool from_supply = c.closure_upstream < 0;
      const S pi = from_supply ? constant(s.pressure, m[j]) : P[c.closure_upstream];
      const S pidot = from_supply ? constant(0.0, m[j]) : Pdot[c.closure_upstream];
      const S dp = smax(S(pi - pa), 0.0);
      Pdot[j] = (dp > 0 ? pidot : constant(0.0, pidot)) * V[j] / c.deployed_volume + dp * Vdot[j] / c.deployed_volume;
    } else {
      Pdot[j] = ((k - 1) * udot - P[j] * Vdot[j]) / V[j];
    }
    dydt[2 * j] = mdot[j] / m_ref_[j];
    dydt[2 * j + 1] = udot / u_ref_[j];
  }
  if (diag) {
    diag->m.resize(n_);
    diag->T.resize(n_);
    diag->P.resize(n_);
    diag->V.resize(n_);
    diag->Vdot.resize(n_);
    for (int j = 0; j < n_; ++j) {
      diag->m[j] = value_of(m[j]);
      diag->T[j] = value_of(T[j]);
      diag->P[j] = value_of(P[j]);
      diag->V[j] = value_of(V[j]);
      diag->Vdot[j] = value_of(Vdot[j]);
    }
  }
}

void GasModel::rhs(double t, const double* y, double* dydt) const {
  ++rhs_evaluations;
  rhs_impl<double>(t, y, dydt);
}

void GasModel::jacobian(double t, const double* y, double* J, double* dfdt) const {
  ++jacobian_evaluations;
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const int N = size();
  std::vector<AD> ya(N), fa(N);
  for (int i = 0; i < N; ++i) ya[i] = AD(y[i], N + 1, i);
  const AD ta(t, N + 1, N);
  rhs_impl<AD>(t, ya.data(), fa.data(), &ta);
  for (int i = 0; i < N; ++i) {
    const Eigen::VectorXd& d = fa[i].derivatives();
    for (int j = 0; j < N; ++j) J[i * N + j] = d.size() ? d[j] : 0.0;
    if (dfdt) dfdt[i] = d.size() ? d[N] : 0.0;
  }
}

void GasModel::events(double t, const double* y, double* g) const {
  std::vector<double> m(n_), U(n_), P(n_), V(n_);
  bool rigid_now[max_compartments];
  for (int j = 0; j < n_; ++j) {
    m[j] = y[2 * j] * m_ref_[j];
    U[j] = y[2 * j + 1] * u_ref_[j];
  }
  volumes(t, m.data(), U.data(), P.data(), V.data(), rigid_now);
  for (std::size_t e = 0; e < event_kind_.size(); ++e) {
    const auto [kind, idx] = event_kind_[e];
    if (!armed_[e]) {
      g[e] = 1.0;
    } else if (kind == 0) {
      const auto& c = spec_.connections[idx];
      const int o = c.opened_by < 0 ? c.a : c.opened_by;
      g[e] = V[o] / spec_.compartments[o].deployed_volume - c.ratio;
    } else {
      // Unclamped closure volume E / P_closure against V*: crosses zero at full deployment.
      const auto& c = spec_.compartments[idx];
      const double pa = spec_.ambient_pressure, E = (spec_.gas.k - 1) * U[idx];
      const double pi = c.closure_upstream < 0 ? spec_.supply.pressure : P[c.closure_upstream];
      const double dp = std::max(pi - pa, 0.0);
      const double p = 0.5 * (pa + std::sqrt(pa * pa + 4 * dp * E / c.deployed_volume));
      g[e] = E / p / c.deployed_volume - 1;
    }
  }
}

std::string GasModel::event_name(int e) const {
  const auto [kind, idx] = event_kind_.at(e);
  if (kind == 0) {
    const auto& c = spec_.connections[idx];
    return "opening " + spec_.compartments[c.a].name + "-" + spec_.compartments[c.b].name;
  }
  return "deployed " + spec_.compartments[idx].name;
}

GasState GasModel::evaluate(double t, const double* y) const {
  GasState st;
  std::vector<double> dydt(2 * n_);
  rhs_impl<double>(t, y, dydt.data(), nullptr, &st);
  return st;
}

}  // namespace gas

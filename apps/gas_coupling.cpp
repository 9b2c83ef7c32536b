#include "apps/gas_coupling.hpp"

namespace inflate_app {

GasCoupling::GasCoupling(const gas::NetworkSpec& spec, const gas::IntegratorSettings& settings)
    : model_(std::make_unique<gas::GasModel>(spec)), ambient_(spec.ambient_pressure) {
  integrator_ = gas::Integrator::create(*model_, settings);
  const std::vector<double> y0 = model_->initial_state();
  integrator_->reset(0.0, y0.data());
  previous_.assign(model_->num_compartments(), 0.0);
  gauge_.assign(model_->num_compartments(), 0.0);
}

void GasCoupling::advance(double t, double dt, bool first, const std::vector<double>& volumes) {
  for (std::size_t j = 0; j < volumes.size(); ++j) {
    model_->set_structure_volume(static_cast<int>(j), volumes[j], first ? 0.0 : (volumes[j] - previous_[j]) / dt);
    previous_[j] = volumes[j];
  }
  // Each membrane step is its own initial-value problem for the gas: V and dV/dt jump here, and
  // an integrator restarted at the jump carries no history across it (measured on the main job:
  // as accurate against an rtol 1e-11 reference as the carried history, 3x fewer right-hand
  // sides). It also makes the integrator's state at a step boundary its whole state, which a
  // checkpoint restores exactly (gas::Integrator::restart_here).
  if (t > integrator_->time()) {
    integrator_->restart_here();
    integrator_->advance_to(t);
  }
  const gas::GasState gs = model_->evaluate(t, integrator_->state().data());
  for (std::size_t j = 0; j < gauge_.size(); ++j) gauge_[j] = gs.P[j] - ambient_;
}

template <class A>
void GasCoupling::state(A& a) {
  a.section("gas_coupling");
  const long long n = static_cast<long long>(gauge_.size());
  a.key("previous_volumes").io(previous_, n).key("gauge_pressures").io(gauge_, n);
}

void GasCoupling::save_state(archive::Writer& w) const {
  const_cast<GasCoupling*>(this)->state(w);
  integrator_->save_state(w);
}

void GasCoupling::load_state(archive::Reader& r) {
  state(r);
  integrator_->load_state(r);
}

void GasCoupling::add_summary(nlohmann::json& summary) const {
  summary["gas_events"] = nlohmann::json::array();
  for (const auto& e : integrator_->events()) summary["gas_events"].push_back({{"name", e.name}, {"time", e.time}});
  summary["gas_rhs_evaluations"] = integrator_->counters().rhs;
}

}  // namespace inflate_app

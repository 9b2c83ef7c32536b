#include "springmass/simulation.hpp"

#include "mechanics/follower_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace springmass {

Simulation::Simulation(const geometry::Mesh& reference, const std::vector<geometry::Vec3>& initial,
                       const mechanics::MembraneModel& model, double dt, double damping_alpha)
    : membrane_(reference, model),
      cd_(lumped_masses(reference, model),
          initial.size() == reference.positions.size()
              ? geometry::flat_positions(initial)
              : throw std::invalid_argument("initial configuration has a different node count than the reference"),
          dt, damping_alpha) {
  cd_.energy().initial_strain = membrane_.strain_energy(cd_.positions().data());
  cd_.energy().strain = cd_.energy().initial_strain;
}

double Simulation::kinetic_energy(const std::vector<int>& nodes) const {
  const std::vector<double>& v = cd_.previous_velocity();
  const std::vector<double>& m = cd_.masses();
  double e2 = 0;
  for (int n : nodes)
    for (int i = 3 * n; i < 3 * n + 3; ++i) e2 += m[n] * v[i] * v[i];
  return 0.5 * e2;
}

double region_volume(const PressureRegion& region, const double* x) {
  return mechanics::enclosed_volume(region.triangles, region.lids, x);
}

int Simulation::add_pressure_region(PressureRegion region) {
  region.schedule = mechanics::make_scatter_schedule(region.triangles);
  regions_.push_back(std::move(region));
  return static_cast<int>(regions_.size()) - 1;
}

void Simulation::compute_forces() {
  std::vector<double>& f_int = cd_.f_int();
  std::vector<double>& f_ext = cd_.f_ext();
  const double* x = cd_.positions().data();
  mechanics::parallel_fill(f_int.data(), static_cast<long>(f_int.size()), 0.0);
  mechanics::parallel_fill(f_ext.data(), static_cast<long>(f_ext.size()), 0.0);
  membrane_.add_internal_forces(x, f_int.data());
  for (const PressureRegion& r : regions_)
    if (r.gauge_pressure != 0) {
      mechanics::add_pressure_forces(r.triangles, r.schedule, r.gauge_pressure, x, f_ext.data());
      mechanics::add_lid_pressure_forces(r.lids, r.gauge_pressure, x, f_ext.data());
    }
  if (extra_) {
    std::vector<double>& f_extra = cd_.f_extra();
    std::fill(f_extra.begin(), f_extra.end(), 0.0);
    // v_{n-1/2}: before the first step the (zero) start velocity
    extra_(x, cd_.latest_velocity().data(), f_extra.data());
  }
}

void Simulation::step(const std::function<void(const StepView&)>* observer) {
  compute_forces();
  cd_.update_velocities(static_cast<bool>(extra_));
  if (observer) {
    cd_.energy().strain = membrane_.strain_energy(cd_.positions().data()) + cd_.elastic_energy();
    (*observer)(cd_.view());
  }
  cd_.update_positions();
}

}  // namespace springmass

#include "mechanics/cable.hpp"

#include "errors/parameter_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mechanics {

double CableMaterial::area() const { return 0.25 * M_PI * diameter * diameter; }
double CableMaterial::axial_stiffness() const { return youngs_modulus * area(); }
double CableMaterial::mass_per_length() const { return density * area(); }
double CableMaterial::wave_speed() const { return std::sqrt(youngs_modulus / density); }

void validate(const CableMaterial& m) {
  auto positive = [](const char* key, double v) {
    if (!(std::isfinite(v) && v > 0)) throw errors::ParameterError(key, "must be finite and > 0, got " + std::to_string(v));
  };
  positive("diameter", m.diameter);
  positive("youngs_modulus", m.youngs_modulus);
  positive("density", m.density);
}

double segment_tension(const CableSegment& s, double l) {
  return l > s.rest_length ? s.axial_stiffness * (l - s.rest_length) / s.rest_length : 0.0;  // Eq C1
}

double segment_energy(const CableSegment& s, double l) {
  const double d = l - s.rest_length;
  return d > 0 ? 0.5 * s.axial_stiffness * d * d / s.rest_length : 0.0;  // Eq C2
}

void CableNetwork::add_segment(const CableSegment& s) {
  if (s.a < 0 || s.b < 0 || s.a == s.b) throw std::invalid_argument("cable segment: needs two different nodes");
  if (!(s.rest_length > 0) || !(s.axial_stiffness > 0) || !(s.mass_per_length >= 0) || !(s.wave_speed > 0))
    throw std::invalid_argument("cable segment: rest length, E A and wave speed must be > 0");
  segments_.push_back(s);
  num_cables_ = std::max(num_cables_, s.cable + 1);
}

namespace {
// |x_b - x_a| and the difference vector.
inline double segment_length(const CableSegment& s, const double* x, double d[3]) {
  for (int c = 0; c < 3; ++c) d[c] = x[3 * s.b + c] - x[3 * s.a + c];
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}
}  // namespace

double CableNetwork::add_forces(const double* x, double* f) const {
  double energy = 0;
  for (const CableSegment& s : segments_) {
    double d[3];
    const double l = segment_length(s, x, d);
    if (!(l > s.rest_length)) continue;  // slack (and l = 0): no force
    const double n_over_l = segment_tension(s, l) / l;
    for (int c = 0; c < 3; ++c) {  // Eq C3
      f[3 * s.a + c] += n_over_l * d[c];
      f[3 * s.b + c] -= n_over_l * d[c];
    }
    energy += segment_energy(s, l);
  }
  return energy;
}

double CableNetwork::strain_energy(const double* x) const {
  double energy = 0;
  for (const CableSegment& s : segments_) {
    double d[3];
    energy += segment_energy(s, segment_length(s, x, d));
  }
  return energy;
}

std::vector<double> CableNetwork::tensions(const double* x) const {
  std::vector<double> t;
  t.reserve(segments_.size());
  for (const CableSegment& s : segments_) {
    double d[3];
    t.push_back(segment_tension(s, segment_length(s, x, d)));
  }
  return t;
}

std::vector<double> CableNetwork::max_tension_per_cable(const double* x) const {
  std::vector<double> t(num_cables_, 0.0);
  for (const CableSegment& s : segments_) {
    double d[3];
    t[s.cable] = std::max(t[s.cable], segment_tension(s, segment_length(s, x, d)));
  }
  return t;
}

void CableNetwork::add_lumped_masses(std::vector<double>& masses) const {
  for (const CableSegment& s : segments_) {
    const double half = 0.5 * s.mass_per_length * s.rest_length;  // Eq C4
    masses.at(s.a) += half;
    masses.at(s.b) += half;
  }
}

double CableNetwork::stable_time_step() const {
  double dt = std::numeric_limits<double>::infinity();
  for (const CableSegment& s : segments_) dt = std::min(dt, s.rest_length / s.wave_speed);  // Eq C5
  return dt;
}

}  // namespace mechanics

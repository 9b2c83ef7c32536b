#include "contact/params.hpp"

#include "errors/parameter_error.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace contact {

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& problem, double value) {
  std::ostringstream s;
  s << problem << " (got " << value << ")";
  throw errors::ParameterError(key, s.str());
}

void require_positive(const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream s;
    s << what << " must be positive and finite (got " << v << ")";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void ContactParams::validate() const {
  if (!(thickness > 0) || !std::isfinite(thickness)) bad("thickness", "must be > 0 and finite", thickness);
  if (!(stiffness >= 0) || !std::isfinite(stiffness)) bad("stiffness", "must be >= 0 and finite", stiffness);
  if (!(damping_ratio >= 0) || !std::isfinite(damping_ratio))
    bad("damping_ratio", "must be >= 0 and finite", damping_ratio);
  if (!(friction >= 0) || !std::isfinite(friction)) bad("friction", "must be >= 0 and finite", friction);
  if (!(friction_velocity > 0) || !std::isfinite(friction_velocity))
    bad("friction_velocity", "must be > 0 and finite", friction_velocity);
  if (!(inside_tolerance >= 0 && inside_tolerance <= 0.5))
    bad("inside_tolerance", "must be in [0, 0.5]", inside_tolerance);
  if (!(crease_angle >= 0 && crease_angle < 3.14159265358979323846))
    bad("crease_angle", "must be in [0, pi)", crease_angle);
  if (exclude_rings < 0) bad("exclude_rings", "must be >= 0", exclude_rings);
  if (!(skin >= 0) || !std::isfinite(skin)) bad("skin", "must be >= 0 and finite", skin);
  if (!(separation >= 0 && separation < 1)) bad("separation", "must be in [0, 1)", separation);
}

double default_stiffness(double e, double t, double a, double l) {
  require_positive("default_stiffness: youngs_modulus", e);
  require_positive("default_stiffness: thickness", t);
  require_positive("default_stiffness: mean_triangle_area", a);
  require_positive("default_stiffness: mean_edge_length", l);
  return e * t * a / (l * l);
}

double default_stiffness(const geometry::Mesh& mesh, double e, double t) {
  if (mesh.num_triangles() == 0) throw std::invalid_argument("default_stiffness: mesh has no triangles");
  return default_stiffness(e, t, geometry::total_area(mesh) / mesh.num_triangles(),
                           geometry::mean_edge_length(mesh));
}

double smallest_mass(const std::vector<double>& m) {
  double best = std::numeric_limits<double>::infinity();
  for (double v : m)
    if (v > 0 && std::isfinite(v) && v < best) best = v;
  if (!std::isfinite(best)) throw std::invalid_argument("contact: no finite positive nodal mass");
  return best;
}

double stable_stiffness(const std::vector<double>& m, double dt) {
  require_positive("stable_stiffness: dt", dt);
  return 0.25 * smallest_mass(m) / (dt * dt);
}

double stable_time_step(const std::vector<double>& m, double k) {
  if (!(k >= 0) || !std::isfinite(k))
    throw std::invalid_argument("stable_time_step: stiffness must be >= 0 and finite");
  if (k == 0) return std::numeric_limits<double>::infinity();
  return 0.5 * std::sqrt(smallest_mass(m) / k);
}

double damping_coefficient(double zeta, double k, double m) { return 2.0 * zeta * std::sqrt(k * m); }

double impact_penetration(double v, double m, double k) { return std::abs(v) * std::sqrt(m / k); }

}  // namespace contact

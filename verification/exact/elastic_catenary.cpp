#include "verification/exact/elastic_catenary.hpp"

#include <cmath>
#include <stdexcept>

namespace verification {

std::array<double, 2> ElasticCatenary::position(double s) const {
  const double w = weight, r0 = V / H, r = (w * s - V) / H;
  const double x = H * s / axial_stiffness + (H / w) * (std::asinh(r) + std::asinh(r0));                          // Eq C6
  const double z = (0.5 * w * s * s - V * s) / axial_stiffness + (H / w) * (std::hypot(1.0, r) - std::hypot(1.0, r0));  // Eq C7
  return {x, z};
}

double ElasticCatenary::tension(double s) const { return std::hypot(H, weight * s - V); }

double ElasticCatenary::sag(double s) const {
  const auto p = position(s);
  return p[0] * height / span - p[1];
}

void ElasticCatenary::solve() {
  // Start: the inextensible catenary (Irvine 1981, Eq 2.x): lambda from the chord and the length.
  const double chord2 = span * span + height * height;
  if (!(length * length > chord2)) throw std::runtime_error("elastic catenary: the cable is not longer than the chord");
  const double lambda = std::sqrt(std::max(3 * ((length * length - height * height) / (span * span) - 1), 1e-6));
  H = weight * span / (2 * lambda);
  V = 0.5 * weight * (-height * std::cosh(lambda) / std::sinh(lambda) + length);
  // Newton on the two end conditions, the Jacobian by central differences (smooth in H, V).
  for (int it = 0; it < 100; ++it) {
    const auto end = position(length);
    const double f0 = end[0] - span, f1 = end[1] - height;
    if (std::abs(f0) + std::abs(f1) < 1e-14 * (span + std::abs(height))) return;
    const double dH = 1e-7 * H, dV = 1e-7 * (std::abs(V) + H);
    auto at = [&](double h_, double v_) {
      ElasticCatenary c = *this;
      c.H = h_, c.V = v_;
      return c.position(length);
    };
    const auto hp = at(H + dH, V), hm = at(H - dH, V), vp = at(H, V + dV), vm = at(H, V - dV);
    const double a = (hp[0] - hm[0]) / (2 * dH), b = (vp[0] - vm[0]) / (2 * dV);
    const double c = (hp[1] - hm[1]) / (2 * dH), d = (vp[1] - vm[1]) / (2 * dV);
    const double det = a * d - b * c;
    double sH = -(d * f0 - b * f1) / det, sV = -(-c * f0 + a * f1) / det;
    // keep H > 0
    while (H + sH <= 0) sH *= 0.5, sV *= 0.5;
    H += sH, V += sV;
  }
  throw std::runtime_error("elastic catenary: Newton did not converge");
}

}  // namespace verification

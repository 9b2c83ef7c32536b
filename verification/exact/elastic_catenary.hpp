#pragma once
// The exact elastic catenary (Irvine, "Cable Structures", 1981, §2.2; derived in
// papers/cables.md §3): a cable of unstrained length L0, axial stiffness EA and weight w per
// unstrained length hangs from support A at the origin to support B at (S, h) (x horizontal, z up,
// gravity -z), with the linear law of mechanics/cable.hpp (Eq C1) and no slack. In the
// unstrained arc length s in [0, L0], with H the horizontal tension and V the upward reaction at A:
//   x(s) = H s / EA + (H / w) [asinh((w s - V) / H) + asinh(V / H)]                       (Eq C6)
//   z(s) = (w s^2 / 2 - V s) / EA + (H / w) [sqrt(1 + ((w s - V)/H)^2) - sqrt(1 + (V/H)^2)] (Eq C7)
// and (H, V) solve x(L0) = S, z(L0) = h (Newton, from the inextensible catenary).

#include <array>

namespace verification {

struct ElasticCatenary {
  double span = 0, height = 0;           // S, h [m]: B at (S, h) relative to A
  double length = 0;                     // L0, unstrained [m]
  double axial_stiffness = 0;            // EA [N]
  double weight = 0;                     // w [N/m] per unstrained length
  double H = 0, V = 0;                   // horizontal tension [N], upward reaction at A [N] (solved)

  // Solves for H and V; throws std::runtime_error if Newton fails (a cable too short to span).
  void solve();
  std::array<double, 2> position(double s) const;  // (x, z) at unstrained arc length s [m]
  double tension(double s) const;                 // sqrt(H^2 + (w s - V)^2) [N]
  double reaction_b() const { return weight * length - V; }  // upward reaction at B [N]
  // Vertical distance of the material point s below the chord A-B [m].
  double sag(double s) const;
};

}  // namespace verification

#pragma once
// Cables: tension-only bars (papers/cables.md), the one cable code of both serial solvers. A
// cable is a chain of straight segments between nodes of the run's node numbering (mesh nodes,
// or nodes the model adds: the interior nodes of a subdivided cable and fixed anchor points).
// A segment of rest length L between nodes a and b carries the axial force
//   N = E A (l - L) / L for l > L, N = 0 when slack (l <= L)                   (Eq C1)
// with l = |x_b - x_a|; its strain energy is W = E A (l - L)^2 / (2 L) for l > L (Eq C2), and
// the nodal forces are f_a = N (x_b - x_a)/l = -f_b = -dW/dx_a (Eq C3): no net force, no net
// moment. Mass rho A L is lumped half to each end (Eq C4); the element's eigenvalue bound with
// that mass is dt = L / sqrt(E / rho) (Eq C5), the bar wave speed on the segment length
// (papers/physics.md §1 "Stability").
//
// Arrays are #nodes*3 flat (node i at [3i, 3i+1, 3i+2]); SI units.

#include <string>
#include <vector>

namespace mechanics {

// The cable material and section. Defaults: the antenna's Kevlar cables, an assumption (the
// paper gives none; papers/cables.md): diameter 1.2 mm, E = 1.31e11 Pa, rho = 1440 kg/m^3.
struct CableMaterial {
  double diameter = 1.2e-3;        // [m]
  double youngs_modulus = 1.31e11;  // [Pa]
  double density = 1440;           // [kg/m^3]
  double area() const;             // pi d^2 / 4 [m^2]
  double axial_stiffness() const;  // E A [N]
  double mass_per_length() const;  // rho A [kg/m]
  double wave_speed() const;       // sqrt(E / rho) [m/s]
};
// Throws errors::ParameterError naming the key (diameter, youngs_modulus, density) unless each is
// finite and > 0.
void validate(const CableMaterial& m);

// One tension-only segment.
struct CableSegment {
  int a = 0, b = 0;             // nodes
  double rest_length = 0;       // L [m] > 0
  double axial_stiffness = 0;   // E A [N]
  double mass_per_length = 0;   // rho A [kg/m]
  double wave_speed = 0;        // sqrt(E / rho) [m/s]
  int cable = 0;                // index of the cable it belongs to
};

// Eq C1: the axial force [N] of a segment at current length l [m] (0 when slack).
double segment_tension(const CableSegment& s, double l);
// Eq C2: the strain energy [J] at length l.
double segment_energy(const CableSegment& s, double l);

// The segments of every cable of a run.
class CableNetwork {
 public:
  // Appends a segment; throws std::invalid_argument for a node < 0, a == b, L <= 0 or EA <= 0.
  void add_segment(const CableSegment& s);
  const std::vector<CableSegment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }
  int num_cables() const { return num_cables_; }

  // f += Eq C3 forces at x; returns the strain energy (Eq C2) [J]. No allocation.
  double add_forces(const double* x, double* f) const;
  double strain_energy(const double* x) const;  // [J]
  // The axial force of every segment at x [N] (segments() order).
  std::vector<double> tensions(const double* x) const;
  // The largest axial force of each cable at x [N] (num_cables() entries).
  std::vector<double> max_tension_per_cable(const double* x) const;
  // Eq C4: masses (#nodes [kg]) += rho A L / 2 at both ends of every segment.
  void add_lumped_masses(std::vector<double>& masses) const;
  // Eq C5: min over segments of L / sqrt(E / rho) [s] (+infinity without segments).
  double stable_time_step() const;

 private:
  std::vector<CableSegment> segments_;
  int num_cables_ = 0;
};

}  // namespace mechanics

// Cost of the self-contact model (contact::ContactModel::add_forces) per step vs triangle count
// on a stack of parallel structured sheets (4 layers, cell l, h* = 0.5 l): "touching" at layer
// spacing 0.8 h* (every node in contact) and "apart" at 3 h* (broad phase only). Reports the
// median time per call, the broad/narrow split, the growth exponent (least-squares slope of
// log time vs log triangles) and the ratio to the membrane internal-force evaluation
// (springmass::Membrane::add_internal_forces, Green, no wrinkling) of the same mesh.
// One thread. Not a test: timings never pass or fail.
// Usage: bench_contact [--quick] [--cell CELL_FACTOR (default 1)]

#include "contact/contact_model.hpp"
#include "geometry/shapes.hpp"
#include "springmass/membrane.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

namespace {

using clock_type = std::chrono::steady_clock;

template <class F>
double median_seconds(F&& f, int reps) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = clock_type::now();
    f();
    t.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// layers sheets of n x n cells on [0,1]^2, layer k at z = k * spacing, odd layers shifted in
// plane by (0.37, 0.61) l so that nodes do not sit exactly above nodes.
geometry::Mesh stack(int n, int layers, double spacing) {
  const geometry::Mesh sheet = geometry::make_structured_rectangle(1, 1, n, n);
  const double l = 1.0 / n;
  geometry::Mesh m;
  for (int k = 0; k < layers; ++k) {
    const int off = m.num_nodes();
    const geometry::Vec3 shift = (k % 2) ? geometry::Vec3(0.37 * l, 0.61 * l, k * spacing)
                                         : geometry::Vec3(0, 0, k * spacing);
    for (const auto& p : sheet.positions) m.positions.push_back(p + shift);
    for (auto t : sheet.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  }
  return m;
}

double slope(const std::vector<double>& n, const std::vector<double>& t) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(t[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  double cell_factor = 1.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--cell") == 0 && i + 1 < argc) cell_factor = std::atof(argv[++i]);
  }
  const int layers = 4;
  const std::vector<int> targets = quick ? std::vector<int>{1000, 10000}
                                         : std::vector<int>{1000, 3000, 10000, 30000, 100000};
  springmass::MembraneModel mm;
  mm.material = {1.08e8, 0.3, 910, 104e-6};
  for (const double spacing_factor : {0.8, 3.0}) {
    std::printf("\nlayer spacing %.1f h* (%s)\n", spacing_factor, spacing_factor < 1 ? "touching" : "apart");
    std::printf("| triangles | active pt | active ee | candidates / tri | contact [ms] | broad [ms] | narrow [ms] "
                "| ns / tri | internal force [ms] | contact / internal |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<double> ns, ts, ratios;
    for (int target : targets) {
      const int n = std::max(2, static_cast<int>(std::lround(std::sqrt(target / (2.0 * layers)))));
      const double l = 1.0 / n, h = 0.5 * l;
      const geometry::Mesh ref = stack(n, layers, spacing_factor * h);
      std::mt19937 gen(1);
      std::uniform_real_distribution<double> u(-1, 1);
      std::vector<double> x(3 * ref.num_nodes()), v(x.size()), f(x.size());
      for (int i = 0; i < ref.num_nodes(); ++i) {
        x[3 * i] = ref.positions[i].x() + 0.05 * l * u(gen);
        x[3 * i + 1] = ref.positions[i].y() + 0.05 * l * u(gen);
        x[3 * i + 2] = ref.positions[i].z() + 0.05 * h * u(gen);
      }
      for (double& q : v) q = 0.01 * u(gen);
      contact::ContactParams p;
      p.thickness = h;
      p.stiffness = contact::default_stiffness(ref, mm.material.youngs_modulus, mm.material.thickness);
      p.damping_ratio = 0.5;
      p.cell_factor = cell_factor;
      contact::ContactModel model(ref, p);
      model.set_masses(springmass::lumped_masses(ref, mm.material.density * mm.material.thickness));
      const double target_seconds = quick ? 0.1 : 0.4;
      model.add_forces(x.data(), v.data(), f.data());  // warm-up: buffers grow
      const double once = model.stats().broad_phase_seconds + model.stats().narrow_phase_seconds;
      const int reps = std::max(5, std::min(400, static_cast<int>(target_seconds / std::max(once, 1e-7))));
      double broad = 0, narrow = 0;
      std::vector<double> bs, nsr;
      const double tc = median_seconds(
          [&] {
            model.add_forces(x.data(), v.data(), f.data());
            bs.push_back(model.stats().broad_phase_seconds);
            nsr.push_back(model.stats().narrow_phase_seconds);
          },
          reps);
      std::sort(bs.begin(), bs.end());
      std::sort(nsr.begin(), nsr.end());
      broad = bs[bs.size() / 2], narrow = nsr[nsr.size() / 2];
      const springmass::Membrane membrane(ref, mm);
      const double ti = median_seconds(
          [&] {
            std::fill(f.begin(), f.end(), 0.0);
            membrane.add_internal_forces(x.data(), f.data());
          },
          std::max(5, std::min(2000, static_cast<int>(target_seconds / 2 / std::max(tc / 20, 1e-8)))));
      const auto& s = model.stats();
      const double nt = ref.num_triangles();
      std::printf("| %d | %d | %d | %.1f | %.3f | %.3f | %.3f | %.0f | %.4f | %.1f |\n", ref.num_triangles(),
                  s.point_triangle_pairs, s.edge_edge_pairs,
                  (s.point_triangle_candidates + s.edge_edge_candidates) / nt, 1e3 * tc, 1e3 * broad, 1e3 * narrow,
                  1e9 * tc / nt, 1e3 * ti, tc / ti);
      ns.push_back(nt), ts.push_back(tc), ratios.push_back(tc / ti);
    }
    std::printf("growth exponent (fit of log time vs log triangles): %.3f; contact / internal-force ratio %.1f - %.1f\n",
                slope(ns, ts), *std::min_element(ratios.begin(), ratios.end()),
                *std::max_element(ratios.begin(), ratios.end()));
  }
  return 0;
}

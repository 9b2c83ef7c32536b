// Cost of the self-contact model (contact::ContactModel::add_forces) per step vs triangle count
// on a stack of parallel structured sheets (4 layers, cell l, h* = HL l, default 0.5; the tube
// scenes and contact_sheet_drop have h* ~ 0.05 l: --hl 0.05): "touching" at layer
// spacing 0.8 h* (every node in contact) and "apart" at 3 h* (broad phase only). Reports the
// median time per call, the broad/narrow split, the growth exponent (least-squares slope of
// log time vs log triangles) and the ratio to the membrane internal-force evaluation
// (springmass::Membrane::add_internal_forces, Green, no wrinkling) of the same mesh.
// Verlet-list variant (ContactParams::skin = SKIN h*, default 0.5): the nodes move every call,
// either by a random walk (each node by a random vector of length 0.01 h* per call) or by a
// drift (each node along its own random direction at 0.01 h* per call, reversing every 100
// calls); reported: the mean (amortised) time per call including the rebuilds, the number of
// calls per rebuild and the ratio to the internal force.
// One thread. Not a test: timings never pass or fail.
// Usage: bench_contact [--quick] [--skin SKIN (units of h*, default 0.5)]
//                      [--hl HL (h* / cell, default 0.5)] [--crease ANGLE_DEG (ContactParams::crease_angle)]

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
#include <time.h>
#include <vector>

namespace {

// Thread CPU time (the machine is shared: wall time counts the other sessions' load)
struct clock_type {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<clock_type, duration>;
  static time_point now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec));
  }
};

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
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured, also into a file
  bool quick = false;
  double skin_factor = 0.5, h_over_l = 0.5, crease_deg = -1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--skin") == 0 && i + 1 < argc) skin_factor = std::atof(argv[++i]);
    if (std::strcmp(argv[i], "--hl") == 0 && i + 1 < argc) h_over_l = std::atof(argv[++i]);
    if (std::strcmp(argv[i], "--crease") == 0 && i + 1 < argc) crease_deg = std::atof(argv[++i]);
  }
  const int layers = 4;
  const std::vector<int> targets = quick ? std::vector<int>{1000, 10000}
                                         : std::vector<int>{1000, 3000, 10000, 30000, 100000};
  mechanics::MembraneModel mm;
  mm.material = {1.08e8, 0.3, 910, 104e-6};
  for (const double spacing_factor : {0.8, 3.0}) {
    std::printf("\nh* = %.3g l, layer spacing %.1f h* (%s)\n", h_over_l, spacing_factor, spacing_factor < 1 ? "touching" : "apart");
    std::printf("| triangles | active pt | active ee | candidates / tri | contact [ms] | broad [ms] | narrow [ms] "
                "| ns / tri | internal force [ms] | contact / internal | skin: stored / tri | walk [ms] | calls / rebuild "
                "| drift [ms] | calls / rebuild | skin rebuild [ms] | walk / internal | drift / internal |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<double> ns, ts, ratios, ts_walk, ratios_skin;
    for (int target : targets) {
      const int n = std::max(2, static_cast<int>(std::lround(std::sqrt(target / (2.0 * layers)))));
      const double l = 1.0 / n, h = h_over_l * l;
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
      if (crease_deg >= 0) p.crease_angle = crease_deg * M_PI / 180;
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
      const contact::ContactStats s = model.stats();
      const double nt = ref.num_triangles();
      // Verlet list with moving nodes: mean time per call (rebuilds included), calls per rebuild
      double skin_ms[2], per_rebuild[2], rebuild_ms = 0, stored_per_tri = 0;
      for (int motion = 0; motion < 2; ++motion) {
        contact::ContactParams ps = p;
        ps.skin = skin_factor * h;
        contact::ContactModel sk(ref, ps);
        sk.set_masses(springmass::lumped_masses(ref, mm.material.density * mm.material.thickness));
        std::vector<double> y = x;
        // pool of random unit vectors; node i uses pool[(i + offset) % pool] (offset random per call)
        const int pool = ref.num_nodes() + 1021;
        std::vector<double> dir(3 * pool);
        std::normal_distribution<double> g(0, 1);
        for (int i = 0; i < pool; ++i) {
          double a = g(gen), b = g(gen), c = g(gen);
          const double len = std::sqrt(a * a + b * b + c * c);
          dir[3 * i] = a / len, dir[3 * i + 1] = b / len, dir[3 * i + 2] = c / len;
        }
        const double step = 0.01 * h;
        const int calls = std::max(100, std::min(1000, static_cast<int>((quick ? 40 : 150) * once / std::max(tc, 1e-7))));
        sk.add_forces(y.data(), v.data(), f.data());  // first build, buffers grow
        const long r0 = sk.broad_phase_rebuilds();
        double total = 0, rebuild_total = 0;
        std::uniform_int_distribution<int> off(0, pool - 1);
        for (int c = 0; c < calls; ++c) {
          const int o = motion == 0 ? off(gen) : 0;
          const double sgn = motion == 0 ? 1.0 : ((c / 100) % 2 == 0 ? 1.0 : -1.0);
          for (int i = 0; i < ref.num_nodes(); ++i) {
            const int j = (i + o) % pool;
            for (int m = 0; m < 3; ++m) y[3 * i + m] += sgn * step * dir[3 * j + m];
          }
          const auto t0 = clock_type::now();
          sk.add_forces(y.data(), v.data(), f.data());
          const double dt_call = std::chrono::duration<double>(clock_type::now() - t0).count();
          total += dt_call;
          if (sk.stats().broad_phase_rebuilt) rebuild_total += dt_call;  // the whole call (CPU time)
        }
        skin_ms[motion] = 1e3 * total / calls;
        const long rebuilds = sk.broad_phase_rebuilds() - r0;
        per_rebuild[motion] = rebuilds > 0 ? static_cast<double>(calls) / rebuilds : static_cast<double>(calls);
        if (motion == 0)
          stored_per_tri = (sk.stats().stored_point_triangle_candidates + sk.stats().stored_edge_edge_candidates) /
                           static_cast<double>(ref.num_triangles());
        if (motion == 1) rebuild_ms = rebuilds > 0 ? 1e3 * rebuild_total / rebuilds : 0.0;
      }
      std::printf("| %d | %d | %d | %.1f | %.3f | %.3f | %.3f | %.0f | %.4f | %.1f | %.1f | %.3f | %.0f | %.3f | %.0f | %.3f | %.1f | %.1f |\n",
                  ref.num_triangles(), s.point_triangle_pairs, s.edge_edge_pairs,
                  (s.point_triangle_candidates + s.edge_edge_candidates) / nt, 1e3 * tc, 1e3 * broad, 1e3 * narrow,
                  1e9 * tc / nt, 1e3 * ti, tc / ti, stored_per_tri, skin_ms[0], per_rebuild[0], skin_ms[1], per_rebuild[1], rebuild_ms,
                  1e-3 * skin_ms[0] / ti, 1e-3 * skin_ms[1] / ti);
      ns.push_back(nt), ts.push_back(tc), ratios.push_back(tc / ti);
      ts_walk.push_back(1e-3 * skin_ms[0]), ratios_skin.push_back(1e-3 * skin_ms[0] / ti);
    }
    std::printf("growth exponent (fit of log time vs log triangles): %.3f; contact / internal-force ratio %.1f - %.1f\n",
                slope(ns, ts), *std::min_element(ratios.begin(), ratios.end()),
                *std::max_element(ratios.begin(), ratios.end()));
    std::printf("skin %.2f h*, random walk: growth exponent %.3f; contact / internal-force ratio %.1f - %.1f\n",
                skin_factor, slope(ns, ts_walk), *std::min_element(ratios_skin.begin(), ratios_skin.end()),
                *std::max_element(ratios_skin.begin(), ratios_skin.end()));
  }
  return 0;
}

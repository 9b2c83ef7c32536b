// Throughput of the spring-mass membrane: internal-force evaluation and the whole time step,
// one thread, on structured sheets of 10^4 and 10^6 triangles. Reports medians of repeated runs.
// Usage: bench_springmass [--quick]

#include "geometry/shapes.hpp"
#include "springmass/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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

springmass::MembraneModel model(springmass::StrainMeasure s, springmass::Wrinkling w) {
  springmass::MembraneModel m;
  m.material = {1.08e8, 0.3, 910, 104e-6};
  m.strain = s;
  m.wrinkling = w;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf("| triangles | model | force eval [ms] | element updates/s | full step [ms] | updates/s (step) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int n : {71, 708}) {  // 2 n^2 triangles: ~1e4 and ~1e6
    if (quick && n > 100) break;
    const geometry::Mesh mesh = geometry::make_structured_rectangle(1.0, 1.0, n, n);
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<geometry::Vec3> x0 = mesh.positions;
    const double h = 1.0 / n;
    for (auto& p : x0) p += 0.01 * h * geometry::Vec3(u(gen), u(gen), u(gen));
    std::vector<double> x(3 * x0.size()), f(3 * x0.size());
    for (std::size_t i = 0; i < x0.size(); ++i)
      for (int c = 0; c < 3; ++c) x[3 * i + c] = x0[i][c];
    const int reps = n > 100 ? 15 : 200;
    struct Variant {
      const char* name;
      springmass::StrainMeasure s;
      springmass::Wrinkling w;
    } variants[] = {{"green", springmass::StrainMeasure::green, springmass::Wrinkling::none},
                    {"linear", springmass::StrainMeasure::linear, springmass::Wrinkling::none},
                    {"green+tension_field", springmass::StrainMeasure::green, springmass::Wrinkling::tension_field}};
    for (const Variant& v : variants) {
      const springmass::MembraneModel mm = model(v.s, v.w);
      const springmass::Membrane mb(mesh, mm);
      const double tf = median_seconds(
          [&] {
            std::fill(f.begin(), f.end(), 0.0);
            mb.add_internal_forces(x.data(), f.data());
          },
          reps);
      springmass::Simulation sim(mesh, x0, mm, 0.5 * springmass::stable_time_step(mesh, mm.material), 10.0);
      springmass::PressureRegion r;
      r.triangles = mesh.triangles;
      r.gauge_pressure = 1.0;
      sim.add_pressure_region(r);
      const double ts = median_seconds([&] { sim.step(); }, reps);
      const double ne = mesh.num_triangles();
      std::printf("| %d | %s | %.3f | %.3g | %.3f | %.3g |\n", mesh.num_triangles(), v.name, 1e3 * tf, ne / tf,
                  1e3 * ts, ne / ts);
    }
  }
  return 0;
}

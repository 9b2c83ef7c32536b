// Throughput of the spring-mass membrane: internal-force evaluation and the whole time step,
// one thread, on structured sheets of 10^4 and 10^6 triangles. Reports medians of repeated runs.
// Usage: bench_springmass [--quick]
//        bench_springmass --disc [--min N] [--max N] [--threads a,b,...] [--reps N] [--clock wall|thread_cpu]: gmsh discs of 10^3 .. 10^6
//          triangles in the mesh's own numbering and renumbered (geometry/renumber.hpp), Green
//          force and whole step (pressure on every triangle) on each thread count (issue #17).

#include "geometry/renumber.hpp"
#include "geometry/shapes.hpp"
#include "mechanics/parallel.hpp"
#include "springmass/simulation.hpp"
#include "bench/bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <random>
#include <vector>

namespace {

using bench::median_seconds;

using clock_type = std::chrono::steady_clock;


mechanics::MembraneModel model(mechanics::StrainMeasure s, mechanics::Wrinkling w) {
  mechanics::MembraneModel m;
  m.material = {1.08e8, 0.3, 910, 104e-6};
  m.strain = s;
  m.wrinkling = w;
  return m;
}

// Median times [s] of the internal force at x0 and of a whole step (pressure on every triangle).
struct Timing {
  double force = 0, step = 0;
};
Timing time_force_and_step(const geometry::Mesh& mesh, const std::vector<geometry::Vec3>& x0,
                           const mechanics::MembraneModel& mm, int reps) {
  const std::vector<double> x = geometry::flat_positions(x0);
  std::vector<double> f(x.size());
  const springmass::Membrane mb(mesh, mm);
  Timing t;
  t.force = median_seconds(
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
  t.step = median_seconds([&] { sim.step(); }, reps);
  return t;
}

// One gmsh disc (radius 1 m) of ~target triangles in both numberings, each thread count.
void disc_row(long target, const std::vector<int>& thread_counts, int reps_given) {
  const double h = std::sqrt(M_PI / (std::sqrt(3.0) / 4 * double(target)));
  const geometry::Mesh user = geometry::make_disc(1.0, h);
  const geometry::Numbering num = geometry::hilbert_numbering(user);
  const mechanics::MembraneModel mm = model(mechanics::StrainMeasure::green, mechanics::Wrinkling::none);
  for (int order = 0; order < 2; ++order) {
    const geometry::Mesh mesh = order == 0 ? user : geometry::renumbered(user, num);
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<geometry::Vec3> x0 = mesh.positions;
    for (auto& p : x0) p += 0.01 * h * geometry::Vec3(u(gen), u(gen), u(gen));
    const double ne = mesh.num_triangles();
    const int reps = reps_given > 0 ? reps_given : std::max(15, static_cast<int>(2e7 / ne));
    for (int nt : thread_counts) {
      mechanics::set_threads(nt);
      const Timing t = time_force_and_step(mesh, x0, mm, reps);
      const double tf = t.force, ts = t.step;
      std::printf("| %d | %s | %.0f | %d | %.4g | %.3g | %.4g | %.2f |\n", mesh.num_triangles(),
                  order == 0 ? "gmsh" : "hilbert", geometry::median_index_spread(mesh), nt, 1e3 * tf, ne / tf, 1e3 * ts,
                  1e9 * ts / ne);
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--disc") == 0) {
    long max_tri = 1000000, min_tri = 1000;
    int reps = 0;  // 0: 15 or more, ~2e7 element updates
    std::vector<int> thread_counts{1};
    for (int i = 2; i + 1 < argc; i += 2) {
      if (std::strcmp(argv[i], "--max") == 0) max_tri = std::atol(argv[i + 1]);
      if (std::strcmp(argv[i], "--min") == 0) min_tri = std::atol(argv[i + 1]);
      if (std::strcmp(argv[i], "--reps") == 0) reps = std::atoi(argv[i + 1]);
      if (std::strcmp(argv[i], "--clock") == 0) bench::use_thread_cpu_time() = std::strcmp(argv[i + 1], "thread_cpu") == 0;
      if (std::strcmp(argv[i], "--threads") == 0) {
        thread_counts.clear();
        std::string list = argv[i + 1];
        for (std::size_t p = 0; p < list.size();) {
          const std::size_t q = list.find(',', p);
          thread_counts.push_back(std::atoi(list.substr(p, q - p).c_str()));
          p = q == std::string::npos ? list.size() : q + 1;
        }
      }
    }
    std::printf("| triangles | numbering | median index spread | threads | Green force [ms] | element updates/s | "
                "step [ms] | step [ns/triangle] |\n|---|---|---|---|---|---|---|---|\n");
    for (long target = min_tri; target <= max_tri; target *= 10) disc_row(target, thread_counts, reps);
    return 0;
  }
  mechanics::set_threads(1);
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf("| triangles | model | force eval [ms] | element updates/s | full step [ms] | updates/s (step) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int n : {71, 708}) {  // 2 n^2 triangles: ~1e4 and ~1e6
    if (quick && n > 100) break;
    const bench::PerturbedSheet sheet = bench::perturbed_sheet(n);
    const geometry::Mesh& mesh = sheet.mesh;
    const std::vector<geometry::Vec3>& x0 = sheet.x0;
    const int reps = n > 100 ? 15 : 200;
    struct Variant {
      const char* name;
      mechanics::StrainMeasure s;
      mechanics::Wrinkling w;
    } variants[] = {{"green", mechanics::StrainMeasure::green, mechanics::Wrinkling::none},
                    {"linear", mechanics::StrainMeasure::linear, mechanics::Wrinkling::none},
                    {"green+tension_field", mechanics::StrainMeasure::green, mechanics::Wrinkling::tension_field}};
    for (const Variant& v : variants) {
      const mechanics::MembraneModel mm = model(v.s, v.w);
      const Timing t = time_force_and_step(mesh, x0, mm, reps);
      const double tf = t.force, ts = t.step;
      const double ne = mesh.num_triangles();
      std::printf("| %d | %s | %.3f | %.3g | %.3f | %.3g |\n", mesh.num_triangles(), v.name, 1e3 * tf, ne / tf,
                  1e3 * ts, ne / ts);
    }
  }
  return 0;
}

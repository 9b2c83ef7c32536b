#pragma once
// Shared by the benchmarks: median wall time of repeated calls, the perturbed structured sheet.
#include "geometry/shapes.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <random>
#include <vector>

namespace bench {

// The clock of median_seconds: wall time, or the calling thread's CPU time (one-thread runs on a
// shared machine: preemption excluded, the other jobs' use of caches and memory not).
inline bool& use_thread_cpu_time() {
  static bool on = false;
  return on;
}
inline double now_seconds() {
  if (use_thread_cpu_time()) {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Median over reps calls of f() [s].
template <class F>
double median_seconds(F&& f, int reps) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now_seconds();
    f();
    t.push_back(now_seconds() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Unit square, 2 n^2 structured triangles, nodes moved by 1 % of the cell size at random (seed 1):
// x0 as points, x as #nodes*3 [m].
struct PerturbedSheet {
  geometry::Mesh mesh;
  std::vector<geometry::Vec3> x0;
  std::vector<double> x;
};
inline PerturbedSheet perturbed_sheet(int n) {
  PerturbedSheet s;
  s.mesh = geometry::make_structured_rectangle(1.0, 1.0, n, n);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-1, 1);
  s.x0 = s.mesh.positions;
  const double h = 1.0 / n;
  for (auto& p : s.x0) p += 0.01 * h * geometry::Vec3(u(gen), u(gen), u(gen));
  s.x.resize(3 * s.x0.size());
  for (std::size_t i = 0; i < s.x0.size(); ++i)
    for (int c = 0; c < 3; ++c) s.x[3 * i + c] = s.x0[i][c];
  return s;
}

}  // namespace bench

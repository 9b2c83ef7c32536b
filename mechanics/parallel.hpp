#pragma once
// Threads with results that do not depend on the thread count (issue #17, item 2). OpenMP
// (fork-join over plain loops, a persistent thread pool, no code outside the loops; the kernels
// stay templates inlined into their loops: no virtual call, no allocation per step).
//
// Determinism by construction: the work is cut into blocks of a FIXED size (kBlock items, not a
// share per thread), and
//  - scatters (element forces summed into nodes): the blocks are coloured so that two blocks of
//    one colour share no node; colours run one after the other, the blocks of a colour in
//    parallel, each block's elements in order. A node's contributions then arrive in the same
//    order (colour by colour, element by element) for any thread count, 1 included.
//  - sums (volumes, energies, the node update's power sums): one partial per block, added in
//    block order by one thread.
// Only whether threads are used depends on N (and on parallel_min()); the arithmetic does not.

#include <algorithm>
#include <array>
#include <vector>

namespace mechanics {

// Items per block of every scatter and sum (elements, triangles, nodes; dofs: 3 kBlock).
constexpr int kBlock = 512;

// The thread count of the kernels: n >= 1, or 0 = every core (omp_get_num_procs). Default: every core.
void set_threads(int n);
int threads();
// The smallest loop (items) worth threads; below it the same blocks run on one thread.
// Default 16384; 0 = always (the tests use it to exercise threads on small meshes).
void set_parallel_min(long items);
long parallel_min();
inline bool use_threads(long items) { return items >= parallel_min() && threads() > 1; }

// A coloured block schedule of a list of triangles (node index triples) for a scatter.
struct ScatterSchedule {
  int items = 0;                  // triangles
  std::vector<int> color_begin;   // #colours + 1 offsets into blocks
  std::vector<int> blocks;        // block indices, colour by colour, ascending within a colour
  int num_colors() const { return static_cast<int>(color_begin.size()) - 1; }
  // body(begin, end) for every block [begin, end) of triangles, colour after colour.
  template <class Body>
  void run(Body&& body) const;
};
// Greedy colouring of the blocks in block order (a block takes the smallest colour that none of
// the blocks sharing a node with it has). Deterministic.
ScatterSchedule make_scatter_schedule(const std::array<int, 3>* triangles, int count);
inline ScatterSchedule make_scatter_schedule(const std::vector<std::array<int, 3>>& t) {
  return make_scatter_schedule(t.data(), static_cast<int>(t.size()));
}

template <class Body>
void ScatterSchedule::run(Body&& body) const {
  const int n = items;
  const int ncol = num_colors();
  const int* cb = color_begin.data();
  const int* bl = blocks.data();
  if (!use_threads(n)) {  // the same blocks in the same order, without entering the runtime
    for (int c = 0; c < ncol; ++c)
      for (int k = cb[c]; k < cb[c + 1]; ++k) body(bl[k] * kBlock, std::min(n, (bl[k] + 1) * kBlock));
    return;
  }
#pragma omp parallel
  for (int c = 0; c < ncol; ++c) {
#pragma omp for schedule(static)
    for (int k = cb[c]; k < cb[c + 1]; ++k) {
      const int b = bl[k];
      body(b * kBlock, std::min(n, (b + 1) * kBlock));
    }  // the implicit barrier closes the colour
  }
}

// Partials of a blocked sum, one per block, kept per calling thread and type (grown, never shrunk:
// no allocation once the largest loop has run).
template <class T>
std::vector<T>& block_partials(long blocks) {
  static thread_local std::vector<T> p;
  if (static_cast<long>(p.size()) < blocks) p.resize(blocks);
  return p;
}

// sum over the blocks [b block, (b+1) block) of [0, n) of part(begin, end), added in block order.
// T: default-constructible (zero) with +=.
template <class T, class Part>
T blocked_sum(long n, long block, Part&& part) {
  const long nb = (n + block - 1) / block;
  T* p = block_partials<T>(nb).data();
  if (use_threads(n)) {
#pragma omp parallel for schedule(static)
    for (long b = 0; b < nb; ++b) p[b] = part(b * block, std::min(n, (b + 1) * block));
  } else {  // serial: no fork-join call into the OpenMP runtime (~5 % of a small mesh's step)
    for (long b = 0; b < nb; ++b) p[b] = part(b * block, std::min(n, (b + 1) * block));
  }
  T s{};
  for (long b = 0; b < nb; ++b) s += p[b];
  return s;
}

// body(begin, end) over blocks of [0, n), in parallel (no reduction: independent items).
template <class Body>
void parallel_blocks(long n, long block, Body&& body) {
  const long nb = (n + block - 1) / block;
  if (use_threads(n)) {
#pragma omp parallel for schedule(static)
    for (long b = 0; b < nb; ++b) body(b * block, std::min(n, (b + 1) * block));
  } else {
    for (long b = 0; b < nb; ++b) body(b * block, std::min(n, (b + 1) * block));
  }
}

// v[i] = value over [0, n).
void parallel_fill(double* v, long n, double value);

}  // namespace mechanics

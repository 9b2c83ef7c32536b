#include "mechanics/parallel.hpp"

#include <omp.h>

#include <stdexcept>
#include <utility>

namespace mechanics {

namespace {
long g_parallel_min = 16384;
}

void set_threads(int n) {
  if (n < 0) throw std::invalid_argument("threads: must be >= 0 (0 = every core)");
  omp_set_num_threads(n == 0 ? omp_get_num_procs() : n);
}

int threads() { return omp_get_max_threads(); }

void set_parallel_min(long items) {
  if (items < 0) throw std::invalid_argument("parallel_min: must be >= 0");
  g_parallel_min = items;
}

long parallel_min() { return g_parallel_min; }

ScatterSchedule make_scatter_schedule(const std::array<int, 3>* tri, int count) {
  ScatterSchedule s;
  s.items = count;
  const int nb = (count + kBlock - 1) / kBlock;
  // (node, block) pairs, then the blocks that share a node
  std::vector<std::pair<int, int>> nb_pairs;
  nb_pairs.reserve(3 * static_cast<std::size_t>(count));
  for (int t = 0; t < count; ++t)
    for (int k = 0; k < 3; ++k) nb_pairs.emplace_back(tri[t][k], t / kBlock);
  std::sort(nb_pairs.begin(), nb_pairs.end());
  nb_pairs.erase(std::unique(nb_pairs.begin(), nb_pairs.end()), nb_pairs.end());
  std::vector<std::pair<int, int>> adj;  // (block, neighbour block)
  for (std::size_t i = 0; i < nb_pairs.size();) {
    std::size_t j = i;
    while (j < nb_pairs.size() && nb_pairs[j].first == nb_pairs[i].first) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = i; b < j; ++b)
        if (a != b) adj.emplace_back(nb_pairs[a].second, nb_pairs[b].second);
    i = j;
  }
  std::sort(adj.begin(), adj.end());
  adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
  std::vector<int> color(nb, -1), adj_begin(nb + 1, 0);
  for (const auto& e : adj) ++adj_begin[e.first + 1];
  for (int b = 0; b < nb; ++b) adj_begin[b + 1] += adj_begin[b];
  int ncol = 0;
  std::vector<char> used;
  for (int b = 0; b < nb; ++b) {
    used.assign(ncol + 1, 0);
    for (int k = adj_begin[b]; k < adj_begin[b + 1]; ++k) {
      const int c = color[adj[k].second];
      if (c >= 0) used[c] = 1;
    }
    int c = 0;
    while (used[c]) ++c;
    color[b] = c;
    ncol = std::max(ncol, c + 1);
  }
  s.color_begin.assign(ncol + 1, 0);
  for (int b = 0; b < nb; ++b) ++s.color_begin[color[b] + 1];
  for (int c = 0; c < ncol; ++c) s.color_begin[c + 1] += s.color_begin[c];
  s.blocks.resize(nb);
  std::vector<int> fill(s.color_begin.begin(), s.color_begin.end() - 1);
  for (int b = 0; b < nb; ++b) s.blocks[fill[color[b]]++] = b;
  return s;
}

void parallel_fill(double* v, long n, double value) {
  parallel_blocks(n, 8 * kBlock, [&](long b, long e) { std::fill(v + b, v + e, value); });
}

}  // namespace mechanics

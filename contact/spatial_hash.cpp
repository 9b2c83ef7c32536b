#include "contact/spatial_hash.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace contact {

void SpatialHash::build(const double* points, std::size_t n, double cell_size) {
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw std::invalid_argument("SpatialHash::build: cell_size must be > 0 and finite");
  cell_ = cell_size;
  inv_cell_ = 1.0 / cell_size;
  // 2 x #items buckets rounded up to a power of two (at least 2)
  const std::size_t want = std::max<std::size_t>(2, 2 * n);
  int bits = 1;
  while ((std::size_t{1} << bits) < want && bits < 31) ++bits;
  shift_ = 64 - bits;
  const std::size_t nb = std::size_t{1} << bits;
  start_.assign(nb + 1, 0);
  point_bucket_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = points + 3 * i;
    const std::uint32_t b = bucket(cell_index(p[0]), cell_index(p[1]), cell_index(p[2]));
    point_bucket_[i] = b;
    ++start_[b + 1];
  }
  for (std::size_t b = 0; b < nb; ++b) start_[b + 1] += start_[b];
  entries_.resize(n);
  // scatter with start_[b] as the running cursor, then shift the starts back
  for (std::size_t i = 0; i < n; ++i) {
    Entry& e = entries_[start_[point_bucket_[i]]++];
    e.p[0] = points[3 * i], e.p[1] = points[3 * i + 1], e.p[2] = points[3 * i + 2];
    e.item = static_cast<int>(i);
  }
  for (std::size_t b = nb; b > 0; --b) start_[b] = start_[b - 1];
  start_[0] = 0;
}

bool UniformGrid::build(const double* points, std::size_t n, double cell_size, std::size_t max_cells) {
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw std::invalid_argument("UniformGrid::build: cell_size must be > 0 and finite");
  entries_.clear();
  start_.clear();
  cell_ = cell_size;
  inv_cell_ = 1.0 / cell_size;
  if (n == 0) return true;
  for (int m = 0; m < 3; ++m) bb_lo_[m] = bb_hi_[m] = points[m];
  for (std::size_t i = 1; i < n; ++i)
    for (int m = 0; m < 3; ++m) {
      const double v = points[3 * i + m];
      bb_lo_[m] = std::min(bb_lo_[m], v);
      bb_hi_[m] = std::max(bb_hi_[m], v);
    }
  double cells = 1;
  for (int m = 0; m < 3; ++m) {
    const double d = std::floor((bb_hi_[m] - bb_lo_[m]) * inv_cell_) + 1;
    if (!std::isfinite(d)) throw std::invalid_argument("UniformGrid::build: non-finite points");
    cells *= d;
    if (cells > static_cast<double>(max_cells)) return false;
    dims_[m] = static_cast<std::int64_t>(d);
  }
  const std::size_t nc = static_cast<std::size_t>(cells);
  start_.assign(nc + 1, 0);
  point_cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = points + 3 * i;
    const std::int64_t c = (clamped_index(p[2], 2) * dims_[1] + clamped_index(p[1], 1)) * dims_[0] +
                           clamped_index(p[0], 0);
    point_cell_[i] = static_cast<std::uint32_t>(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  entries_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Entry& e = entries_[start_[point_cell_[i]]++];
    e.p[0] = points[3 * i], e.p[1] = points[3 * i + 1], e.p[2] = points[3 * i + 2];
    e.item = static_cast<int>(i);
  }
  for (std::size_t c = nc; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
  return true;
}

}  // namespace contact

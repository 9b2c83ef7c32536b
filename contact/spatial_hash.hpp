#pragma once
// Uniform spatial hash of points (the broad phase of the contact model). Every point is entered
// in the grid cell that contains it; cells are hashed into a power-of-two table (about two
// buckets per point) filled by a counting sort, each entry holding the point's coordinates
// next to its index so that queries filter in contiguous memory. Rebuilt from scratch by
// build(); buffers keep their capacity, so rebuilding a grid of the same (or smaller) size
// allocates nothing. A query visits the buckets of the cells its box overlaps and reports the
// points of those buckets that lie in the box; a point may be reported twice if two cells of
// the query share a bucket, so callers deduplicate.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace contact {

struct Box {
  double lo[3], hi[3];  // [m]
};

inline bool overlap(const Box& a, const Box& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

class SpatialHash {
 public:
  // points: #items x 3 coordinates [m] (item i at points[3i..3i+2]); cell_size [m] > 0.
  void build(const double* points, std::size_t num_items, double cell_size);

  // Calls visit(item) for the points inside box (closed), see the header comment.
  template <class F>
  void query(const Box& box, F&& visit) const {
    std::int64_t lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      lo[m] = cell_index(box.lo[m]);
      hi[m] = cell_index(box.hi[m]);
    }
    for (std::int64_t ix = lo[0]; ix <= hi[0]; ++ix)
      for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
        for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz) {
          const std::uint32_t b = bucket(ix, iy, iz);
          for (std::uint32_t e = start_[b]; e < start_[b + 1]; ++e) {
            const Entry& en = entries_[e];
            if (en.p[0] >= box.lo[0] && en.p[0] <= box.hi[0] && en.p[1] >= box.lo[1] && en.p[1] <= box.hi[1] &&
                en.p[2] >= box.lo[2] && en.p[2] <= box.hi[2])
              visit(en.item);
          }
        }
  }

  // Same, but every point inside box is reported exactly once: a point is reported only while
  // the query visits its own cell (the cell index is recomputed from the stored coordinates with
  // the same floor(x / cell) as build(), so the test is exact), which drops the duplicates of
  // shared buckets and the points of colliding cells without a per-item stamp array. The box
  // test is branch-free (the outcome is unpredictable).
  template <class F>
  void query_once(const Box& box, F&& visit) const {
    std::int64_t lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      lo[m] = cell_index(box.lo[m]);
      hi[m] = cell_index(box.hi[m]);
    }
    for (std::int64_t ix = lo[0]; ix <= hi[0]; ++ix)
      for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
        for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz) {
          const std::uint32_t b = bucket(ix, iy, iz);
          const Entry* e = entries_.data() + start_[b];
          const Entry* end = entries_.data() + start_[b + 1];
          for (; e != end; ++e) {
            const bool in = (e->p[0] >= box.lo[0]) & (e->p[0] <= box.hi[0]) & (e->p[1] >= box.lo[1]) &
                            (e->p[1] <= box.hi[1]) & (e->p[2] >= box.lo[2]) & (e->p[2] <= box.hi[2]);
            if (in && cell_index(e->p[0]) == ix && cell_index(e->p[1]) == iy && cell_index(e->p[2]) == iz)
              visit(e->item);
          }
        }
  }

  double cell_size() const { return cell_; }
  std::size_t num_entries() const { return entries_.size(); }
  std::size_t num_buckets() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  struct Entry {
    double p[3];
    int item;
  };
  std::int64_t cell_index(double x) const { return static_cast<std::int64_t>(std::floor(x * inv_cell_)); }
  std::uint32_t bucket(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
    const std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full ^
                            static_cast<std::uint64_t>(iz) * 0x165667B19E3779F9ull;
    return static_cast<std::uint32_t>((h ^ (h >> 29)) >> shift_);
  }

  double cell_ = 1, inv_cell_ = 1;
  int shift_ = 63;
  std::vector<std::uint32_t> start_;         // #buckets + 1
  std::vector<std::uint32_t> point_bucket_;  // #items
  std::vector<Entry> entries_;               // #items, sorted by bucket
};

// Dense uniform grid of points over their bounding box (the default broad phase of the contact
// model). Cells are numbered x fastest and filled by a counting sort, so the cells of one x-row
// of a query box are one contiguous range of entries: a query visits (#y cells) x (#z cells)
// ranges instead of one hash bucket per cell, with no duplicates and no hashing. build() refuses
// (returns false) when the grid would need more than max_cells cells (sparse point sets: use
// SpatialHash). Buffers keep their capacity.
class UniformGrid {
 public:
  // points: #items x 3 coordinates [m]; cell_size [m] > 0 (finite). Returns false, leaving the
  // grid empty, if the bounding box needs more than max_cells cells of that size.
  bool build(const double* points, std::size_t num_items, double cell_size, std::size_t max_cells);

  // Calls visit(item) exactly once for each point inside box (closed).
  template <class F>
  void query(const Box& box, F&& visit) const {
    if (entries_.empty()) return;
    std::int64_t lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      if (box.hi[m] < bb_lo_[m] || box.lo[m] > bb_hi_[m] || !(box.lo[m] <= box.hi[m])) return;
      lo[m] = clamped_index(box.lo[m], m);
      hi[m] = clamped_index(box.hi[m], m);
    }
    for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz)
      for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy) {
        const std::int64_t row = (iz * dims_[1] + iy) * dims_[0];
        const Entry* e = entries_.data() + start_[row + lo[0]];
        const Entry* end = entries_.data() + start_[row + hi[0] + 1];
        for (; e != end; ++e) {
          const bool in = (e->p[0] >= box.lo[0]) & (e->p[0] <= box.hi[0]) & (e->p[1] >= box.lo[1]) &
                          (e->p[1] <= box.hi[1]) & (e->p[2] >= box.lo[2]) & (e->p[2] <= box.hi[2]);
          if (in) visit(e->item);
        }
      }
  }

  double cell_size() const { return cell_; }
  std::size_t num_cells() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  struct Entry {
    double p[3];
    int item;
  };
  // floor((x - lo) / cell) clamped to [0, dims - 1]; monotone in x, so a point inside a box lies
  // in a cell between the box's clamped corner cells.
  std::int64_t clamped_index(double x, int m) const {
    const double t = (x - bb_lo_[m]) * inv_cell_;
    if (!(t > 0)) return 0;
    if (t >= static_cast<double>(dims_[m] - 1)) return dims_[m] - 1;
    return static_cast<std::int64_t>(t);
  }

  double cell_ = 1, inv_cell_ = 1;
  double bb_lo_[3] = {0, 0, 0}, bb_hi_[3] = {0, 0, 0};
  std::int64_t dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_;        // #cells + 1
  std::vector<std::uint32_t> point_cell_;   // #items
  std::vector<Entry> entries_;              // #items, sorted by cell
};

}  // namespace contact

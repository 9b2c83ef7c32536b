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

}  // namespace contact

#pragma once
// Bounding-volume hierarchy of axis-aligned boxes for the self-overlap query of the broad phase
// (contact/README.md §5): every unordered pair of overlapping boxes, reported once, by the
// simultaneous descent of the tree against itself (a node against itself: its two children
// against themselves and against each other; two nodes: nothing if their boxes are apart, else
// the larger one split). The work is proportional to the overlapping node pairs, about
// #boxes + #overlapping pairs, whatever the density: a stack of folded layers costs no more
// than a flat sheet with the same overlaps (a uniform grid of midpoints scans every point in a
// box widened by the largest box, ~4x the overlaps in the stowed Z-fold).
//
// update() refits the tree to new boxes in O(n) and rebuilds its topology (median splits of the
// box centres along the longest axis, O(n log n)) only when the boxes' count changed or the
// refitted nodes have grown: their summed half-perimeters, relative to the boxes' own, more than
// 1.5x the ratio right after the last build (layers that lay together in one node have parted).
// The topology changes the order of the pairs, never the set; callers that need a fixed order
// sort. No allocation once the buffers have grown.

#include <cstddef>
#include <utility>
#include <vector>

namespace contact {

struct Box {
  double lo[3], hi[3];  // [m]
};

inline bool overlap(const Box& a, const Box& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

class BoxTree {
 public:
  // boxes: n boxes [m] (item i = boxes[i]); the tree keeps a copy in leaf order.
  void update(const Box* boxes, std::size_t n);

  // Calls visit(i, j) once for every unordered pair of items i != j whose boxes overlap (closed).
  template <class F>
  void for_each_overlapping_pair(F&& visit) {
    const int* item = order_.data();
    for_each_overlapping_slot_pair([&](int i, int j) { visit(item[i], item[j]); });
  }
  // The same pairs as slots, the items' places in leaf order (item = order()[slot]): callers that
  // keep their per-item data in that order read it nearly sequentially (pairs are near in space,
  // and so in leaf order).
  template <class F>
  void for_each_overlapping_slot_pair(F&& visit);
  const std::vector<int>& order() const { return order_; }

  long topology_builds() const { return builds_; }
  std::size_t size() const { return order_.size(); }

 private:
  static constexpr int leaf_size = 4;
  struct Node {
    Box box;
    int right = -1;  // internal: the right child (the left child is the next node)
    int begin = 0;   // leaf: items order_[begin, begin + count)
    int count = 0;   // > 0 for a leaf
  };
  int build(int begin, int end);  // node of the items order_[begin, end); returns its index
  double refit();                 // node boxes from leaf_boxes_; returns sum of node half-perimeters

  std::vector<Node> nodes_;       // depth-first: parents before children
  std::vector<int> order_;        // items in leaf order
  std::vector<Box> leaf_boxes_;   // the items' boxes in leaf order
  std::vector<double> centre_;    // build scratch: #items x 3 box centres [m]
  std::vector<std::pair<int, int>> stack_;  // traversal scratch: node pairs
  double built_ratio_ = 0;        // sum node / sum item half-perimeters right after the last build
  long builds_ = 0;
};

namespace box_tree_detail {
inline double half_perimeter(const Box& b) {
  return (b.hi[0] - b.lo[0]) + (b.hi[1] - b.lo[1]) + (b.hi[2] - b.lo[2]);
}
}  // namespace box_tree_detail

template <class F>
void BoxTree::for_each_overlapping_slot_pair(F&& visit) {
  if (nodes_.empty()) return;
  const Box* lb = leaf_boxes_.data();
  const Node* node = nodes_.data();
  // Pairs (a, b) on the stack are a node with itself, or two nodes whose boxes overlap.
  if (stack_.size() < 64) stack_.resize(64);
  std::size_t top = 0;
  stack_[top++] = {0, 0};
  auto push = [&](int a, int b) {
    if (top + 1 > stack_.size()) stack_.resize(2 * stack_.size());
    stack_[top++] = {a, b};
  };
  while (top > 0) {
    const auto [a, b] = stack_[--top];
    const Node& A = node[a];
    if (a == b) {
      if (A.count > 0) {
        for (int i = A.begin; i < A.begin + A.count; ++i)
          for (int j = i + 1; j < A.begin + A.count; ++j)
            if (overlap(lb[i], lb[j])) visit(i, j);
      } else {
        const int l = a + 1, r = A.right;
        if (overlap(node[l].box, node[r].box)) push(l, r);
        push(r, r);
        push(l, l);
      }
      continue;
    }
    const Node& B = node[b];
    if (A.count > 0 && B.count > 0) {
      for (int i = A.begin; i < A.begin + A.count; ++i) {
        if (!overlap(lb[i], B.box)) continue;
        for (int j = B.begin; j < B.begin + B.count; ++j)
          if (overlap(lb[i], lb[j])) visit(i, j);
      }
    } else if (B.count > 0 ||
               (A.count == 0 && box_tree_detail::half_perimeter(A.box) >= box_tree_detail::half_perimeter(B.box))) {
      if (overlap(node[A.right].box, B.box)) push(A.right, b);
      if (overlap(node[a + 1].box, B.box)) push(a + 1, b);
    } else {
      if (overlap(A.box, node[B.right].box)) push(a, B.right);
      if (overlap(A.box, node[b + 1].box)) push(a, b + 1);
    }
  }
}

}  // namespace contact

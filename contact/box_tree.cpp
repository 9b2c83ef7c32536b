#include "contact/box_tree.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace contact {

namespace {
// A quotient of 1.5 lets a refitted tree be at most that much looser than a fresh one before
// it is rebuilt; a rebuild costs about log2(n / 4) refits (one nth_element pass per level).
constexpr double max_growth = 1.5;

Box merged(const Box& a, const Box& b) {
  Box m;
  for (int k = 0; k < 3; ++k) {
    m.lo[k] = std::min(a.lo[k], b.lo[k]);
    m.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
  return m;
}
}  // namespace

void BoxTree::update(const Box* boxes, std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max() / 2))
    throw std::invalid_argument("BoxTree::update: too many boxes");
  double items = 0;
  for (std::size_t i = 0; i < n; ++i) items += box_tree_detail::half_perimeter(boxes[i]);
  const bool same_items = order_.size() == n && !nodes_.empty();
  if (same_items) {
    for (std::size_t k = 0; k < n; ++k) leaf_boxes_[k] = boxes[order_[k]];
    const double nodes = refit();
    // a degenerate set (all boxes points) has items = 0: nothing to compare, keep the tree
    if (!(items > 0) || nodes <= max_growth * built_ratio_ * items) return;
  }
  // (re)build the topology
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<int>(i);
  centre_.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) centre_[3 * i + k] = 0.5 * (boxes[i].lo[k] + boxes[i].hi[k]);
  nodes_.clear();
  if (n == 0) return;
  build(0, static_cast<int>(n));
  leaf_boxes_.resize(n);
  for (std::size_t k = 0; k < n; ++k) leaf_boxes_[k] = boxes[order_[k]];
  const double nodes = refit();
  built_ratio_ = items > 0 ? nodes / items : 0;
  ++builds_;
}

// Median split along the longest axis of the item centres (nth_element: O(n) per level).
int BoxTree::build(int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= leaf_size) {
    nodes_[index].begin = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = centre_[3 * order_[begin] + k];
  for (int i = begin + 1; i < end; ++i)
    for (int k = 0; k < 3; ++k) {
      const double c = centre_[3 * order_[i] + k];
      lo[k] = std::min(lo[k], c);
      hi[k] = std::max(hi[k], c);
    }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  const int mid = begin + (end - begin) / 2;
  const double* c = centre_.data();
  // ties broken by the item index: the topology is a function of the boxes alone
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [c, axis](int i, int j) {
    const double ci = c[3 * i + axis], cj = c[3 * j + axis];
    return ci < cj || (ci == cj && i < j);
  });
  build(begin, mid);
  const int right = build(mid, end);
  nodes_[index].right = right;
  return index;
}

// Children come after their parent (depth-first numbering), so one backward pass refits.
double BoxTree::refit() {
  double sum = 0;
  for (int a = static_cast<int>(nodes_.size()) - 1; a >= 0; --a) {
    Node& node = nodes_[a];
    if (node.count > 0) {
      node.box = leaf_boxes_[node.begin];
      for (int i = node.begin + 1; i < node.begin + node.count; ++i) node.box = merged(node.box, leaf_boxes_[i]);
    } else {
      node.box = merged(nodes_[a + 1].box, nodes_[node.right].box);
    }
    sum += box_tree_detail::half_perimeter(node.box);
  }
  return sum;
}

}  // namespace contact

#pragma once
// The grid search's open tables (private to the search area): a 4-ary heap for any priority and
// a bucket queue for the traditional A*'s nearly monotone one. Both pop lower F first, then
// deeper G.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skyplan {
namespace gridsearch {

/// One open-table entry: a node key (or kGoalPoint) with its priority F when pushed.
struct HeapEntry {
  double f;
  double g;  ///< tie-break: deeper nodes first
  std::uint64_t idx;
};

/// 4-ary min-heap with lazy deletion (stale entries are skipped when popped): half the depth of a
/// binary heap, and the four children of a node share a cache line pair.
class OpenList {
 public:
  void clear() { h_.clear(); }
  bool empty() const { return h_.empty(); }
  std::size_t size() const { return h_.size(); }
  void push(const HeapEntry& e) {
    h_.push_back(e);
    std::size_t i = h_.size() - 1;
    while (i > 0) {
      const std::size_t p = (i - 1) >> 2;
      if (!before(e, h_[p])) break;
      h_[i] = h_[p];
      i = p;
    }
    h_[i] = e;
  }
  HeapEntry pop() {
    const HeapEntry top = h_.front();
    const HeapEntry last = h_.back();
    h_.pop_back();
    const std::size_t n = h_.size();
    if (n > 0) {
      std::size_t i = 0;
      for (;;) {
        const std::size_t c0 = 4 * i + 1;
        if (c0 >= n) break;
        std::size_t best = c0;
        const std::size_t c_end = std::min(c0 + 4, n);
        for (std::size_t c = c0 + 1; c < c_end; ++c)
          if (before(h_[c], h_[best])) best = c;
        if (!before(h_[best], last)) break;
        h_[i] = h_[best];
        i = best;
      }
      h_[i] = last;
    }
    return top;
  }

 private:
  static bool before(const HeapEntry& a, const HeapEntry& b) {
    return a.f < b.f || (a.f == b.f && a.g > b.g);
  }
  std::vector<HeapEntry> h_;
};

/// Open list for a priority that pops in (almost) non-decreasing order, as the traditional A*'s
/// G + gamma S + H does with a consistent heuristic. Entries go into buckets of a fixed width of
/// the priority: a window of kWindow buckets from the current one, later buckets wait in an
/// overflow list until the window is used up. Only the current bucket is a heap (OpenList), so a
/// push into a later bucket is an append and the heap holds a few hundred entries instead of the
/// whole frontier. The bucket index is a non-decreasing function of F, so the pops come in
/// exactly OpenList's order (lower F, then deeper G) whatever the priorities: an entry at or
/// below the current bucket (a rounding dip, or a heuristic that is not consistent) goes
/// straight into the heap. Only entries equal in both F and G may leave in another order.
class BucketQueue {
 public:
  static constexpr std::size_t kWindow = 4096;

  /// Empties the queue; buckets of `width` start at priority `base`.
  void reset(double base, double width) {
    heap_.clear();
    for (std::size_t b = cur_; b < used_; ++b) window_[b].clear();
    overflow_.clear();
    if (window_.size() < kWindow) window_.resize(kWindow);
    base_ = base;
    inv_width_ = 1.0 / width;
    first_ = cur_ = used_ = 0;
    size_ = 0;
  }
  bool empty() const { return size_ == 0; }
  void push(const HeapEntry& e) {
    ++size_;
    const std::size_t b = bucketOf(e.f);
    if (b <= first_ + cur_) {
      heap_.push(e);
    } else if (b < first_ + kWindow) {
      window_[b - first_].push_back(e);
      used_ = std::max(used_, b - first_ + 1);
    } else {
      overflow_.push_back(e);
    }
  }
  /// Precondition: !empty().
  HeapEntry pop() {
    if (heap_.empty()) advance();
    --size_;
    return heap_.pop();
  }

 private:
  /// Bucket of a priority: floor((f - base) / width), clamped to [0, kMaxBucket] (monotone).
  std::size_t bucketOf(double f) const {
    const double x = (f - base_) * inv_width_;
    if (!(x > 0.0)) return 0;
    return x < kMaxBucket ? std::size_t(x) : std::size_t(kMaxBucket);
  }
  /// Moves the next non-empty bucket into the heap (the heap is empty, the queue is not).
  void advance() {
    while (++cur_ < used_) {
      std::vector<HeapEntry>& bucket = window_[cur_];
      if (bucket.empty()) continue;
      for (const HeapEntry& e : bucket) heap_.push(e);
      bucket.clear();
      return;
    }
    // Window used up: restart it at the lowest overflow bucket (which goes into the heap) and
    // spread the overflow over it.
    std::size_t lowest = std::size_t(kMaxBucket);
    for (const HeapEntry& e : overflow_) lowest = std::min(lowest, bucketOf(e.f));
    first_ = lowest;
    cur_ = used_ = 0;
    std::vector<HeapEntry> rest;
    for (const HeapEntry& e : overflow_) {
      const std::size_t b = bucketOf(e.f) - first_;
      if (b == 0) {
        heap_.push(e);
      } else if (b < kWindow) {
        window_[b].push_back(e);
        used_ = std::max(used_, b + 1);
      } else {
        rest.push_back(e);
      }
    }
    overflow_.swap(rest);
  }

  static constexpr double kMaxBucket = 1e18;
  OpenList heap_;                                  ///< bucket first_ + cur_ (and any below)
  std::vector<std::vector<HeapEntry>> window_;     ///< buckets first_ .. first_ + kWindow - 1
  std::vector<HeapEntry> overflow_;                ///< buckets from first_ + kWindow on
  double base_ = 0.0, inv_width_ = 1.0;
  std::size_t first_ = 0, cur_ = 0, used_ = 0;     ///< used_: window buckets in use (upper bound)
  std::size_t size_ = 0;
};

}  // namespace gridsearch
}  // namespace skyplan

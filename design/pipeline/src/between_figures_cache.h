#pragma once
// The closed-loop figures already computed at the design's points between samples, keyed by the
// point's index and the interpolated gains' bits. A repair round changes a few samples, so the
// Check after it meets the same gains, bit for bit, at most points: AnalyzeClosedLoop of the
// same point's model and gains gives the same figures, so they are taken from here instead of
// another decomposition of the full closed loop (452 states on cogiro: ≈ 0.1 s each).
// Thread-safe: Check fills it from its workers.
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include "cdpm/design/closed_loop.h"
#include "design_criteria.h"

namespace cdpm::detail {

class BetweenFiguresCache final {
 public:
  // Drops every entry and sizes the cache to the plan's points between samples.
  void Reset(int num_between) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.assign(num_between, {});
  }

  std::optional<ClosedLoopFigures> Find(int point, const Gains& gains) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (point < 0 || point >= static_cast<int>(entries_.size())) return std::nullopt;
    for (const Entry& entry : entries_[point]) {
      if (SameGains(entry.gains, gains)) return entry.figures;
    }
    return std::nullopt;
  }

  void Add(int point, const Gains& gains, const ClosedLoopFigures& figures) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (point < 0 || point >= static_cast<int>(entries_.size())) return;
    std::deque<Entry>& kept = entries_[point];
    kept.push_back({gains, figures});
    if (kept.size() > kPerPoint) kept.pop_front();  // bounds the memory: the latest gains
  }

 private:
  // A repair round tries two candidates per failing interval; a few rounds: 4 is plenty.
  static constexpr std::size_t kPerPoint = 4;
  struct Entry {
    Gains gains;
    ClosedLoopFigures figures;
  };
  mutable std::mutex mutex_;
  std::vector<std::deque<Entry>> entries_;
};

}  // namespace cdpm::detail

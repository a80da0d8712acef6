// Axis-aligned boxes bucketed in a uniform hash grid, so that "which boxes
// meet this one" costs about the number of near boxes instead of all of
// them: segment-pair tests of a 100,000-vertex ring or of 10,000 holes
// (before, every pair: 44 s and 55 s for one building). Every insert and
// query charges a work budget; past it the grid stops answering and says so,
// so the caller's fallback depends on the input alone, never on the clock.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace merian::geo2 {

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool meets(const Box& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
  Box padded(double d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
};

// Work units (cells visited + candidates returned) one building's check may
// spend: far above any real footprint (a 100,000-vertex circle needs ~10^6),
// about a second of work.
constexpr long kBoxGridBudget = 40'000'000;

class BoxGrid {
 public:
  // `cell`: the cell edge, about the size of a typical box (closed boxes that
  // touch share a cell, as floor() maps equal coordinates alike).
  explicit BoxGrid(double cell, long budget = kBoxGridBudget)
      : cell_(cell > 0 && std::isfinite(cell) ? cell : 1.0), left_(budget) {}

  bool over_budget() const { return left_ < 0; }

  void insert(const Box& b, uint32_t id) {
    if (id >= seen_.size()) seen_.resize(id + 1, 0);
    long ix0, iy0, ix1, iy1;
    if (!span(b, ix0, iy0, ix1, iy1)) return;
    const long cells = (ix1 - ix0 + 1) * (iy1 - iy0 + 1);
    if (cells > kMaxCellsPerBox) {  // a giant box: checked against every query instead
      big_.push_back({b, id});
      return;
    }
    all_.push_back({b, id});
    for (long ix = ix0; ix <= ix1; ++ix)
      for (long iy = iy0; iy <= iy1; ++iy) grid_[key(ix, iy)].push_back({b, id});
  }

  // Calls f(id) once for every inserted box meeting `b`, in insertion order
  // per cell; f returns true to stop. Returns true when f stopped it.
  template <class F>
  bool query(const Box& b, F&& f) {
    ++stamp_;
    auto visit = [&](const Entry& e) {
      if (--left_ < 0 || seen_[e.id] == stamp_ || !e.box.meets(b)) return false;
      seen_[e.id] = stamp_;
      return f(e.id);
    };
    for (const auto& e : big_)
      if (visit(e)) return true;
    long ix0, iy0, ix1, iy1;
    if (!span(b, ix0, iy0, ix1, iy1)) return false;
    if ((ix1 - ix0 + 1) * (iy1 - iy0 + 1) > static_cast<long>(all_.size())) {  // a giant query: every box once
      for (const auto& e : all_)
        if (visit(e)) return true;
      return false;
    }
    for (long ix = ix0; ix <= ix1 && left_ >= 0; ++ix)
      for (long iy = iy0; iy <= iy1 && left_ >= 0; ++iy) {
        --left_;
        const auto it = grid_.find(key(ix, iy));
        if (it == grid_.end()) continue;
        for (const auto& e : it->second)
          if (visit(e)) return true;
      }
    return false;
  }

 private:
  static constexpr long kMaxCellsPerBox = 64;
  struct Entry {
    Box box;
    uint32_t id;
  };
  bool span(const Box& b, long& ix0, long& iy0, long& ix1, long& iy1) {
    const double lim = 1e9;  // cells from 0 (10^4 km at 1 cm cells): beyond, the work is refused
    const double fx0 = std::floor(b.x0 / cell_), fy0 = std::floor(b.y0 / cell_);
    const double fx1 = std::floor(b.x1 / cell_), fy1 = std::floor(b.y1 / cell_);
    if (!(std::fabs(fx0) < lim && std::fabs(fy0) < lim && std::fabs(fx1) < lim && std::fabs(fy1) < lim)) {
      left_ = -1;
      return false;
    }
    ix0 = static_cast<long>(fx0), iy0 = static_cast<long>(fy0), ix1 = static_cast<long>(fx1), iy1 = static_cast<long>(fy1);
    left_ -= std::min<long>((ix1 - ix0 + 1) * (iy1 - iy0 + 1), kMaxCellsPerBox);
    return left_ >= 0;
  }
  static uint64_t key(long ix, long iy) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32) | static_cast<uint32_t>(iy);
  }
  double cell_;
  long left_;
  uint32_t stamp_ = 0;
  std::vector<uint32_t> seen_;
  std::vector<Entry> big_, all_;  // giant boxes; every other box in insertion order
  std::unordered_map<uint64_t, std::vector<Entry>> grid_;
};

}  // namespace merian::geo2

#pragma once
// Planned yaw: memoised verdicts of PrimitiveKeepsHeading (planner/primitive.h) for the lattice
// search. The verdict is a pure function of the primitive's horizontal start velocity, start
// acceleration (read under jrk control only), heading, yaw rate, inputs, duration and order, and of
// the constraint; not of its position, and the lattice meets the same such primitive at many
// positions. One row per start state (the exact bit patterns of those start values: a different
// rounding of one value is only a miss), one entry per input combination of the search (the
// caller's index: control combination x yaw input). The memo is emptied by Clear (the search
// calls it when it starts), when the constants it was filled under (duration, order, constraint,
// number of entries, the caller's input-set identity) change, and when it outgrows kMaxRows.
#include <array>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "planner/primitive.h"

namespace quadloop::planner {

class HeadingMemo {
 public:
  static constexpr std::size_t kMaxRows = std::size_t{1} << 16;

  /// PrimitiveKeepsHeading(pr, hc), memoised under pr's start state and `entry` in [0,
  /// n_entries). `inputs`: what identifies the caller's input sets (entry i must always stand for
  /// the same inputs under the same `inputs`).
  bool Keeps(const Primitive& pr, const HeadingConstraint& hc, int entry, int n_entries,
             const std::array<std::uint64_t, 3>& inputs) {
    const bool jrk = pr.order == ControlOrder::kJrk;  // only jrk reads the start acceleration
    const Context context = {Bits(pr.dt),
                             static_cast<std::uint64_t>(pr.order),
                             Bits(hc.half_angle),
                             Bits(hc.speed_threshold),
                             static_cast<std::uint64_t>(hc.pieces),
                             static_cast<std::uint64_t>(n_entries),
                             inputs[0],
                             inputs[1],
                             inputs[2]};
    if (context != context_) {
      Clear();
      context_ = context;
    }
    const State state = {
        Bits(pr.start.v.x()),           Bits(pr.start.v.y()), jrk ? Bits(pr.start.a.x()) : 0,
        jrk ? Bits(pr.start.a.y()) : 0, Bits(pr.start.yaw),   Bits(pr.start.yaw_rate)};
    if (last_row_ == nullptr || state != last_state_) {
      if (rows_.size() >= kMaxRows) Clear();
      std::vector<std::int8_t>& row = rows_[state];
      if (row.empty()) row.assign(static_cast<std::size_t>(n_entries), -1);
      last_state_ = state;
      last_row_ = &row;
    }
    std::int8_t& verdict = (*last_row_)[static_cast<std::size_t>(entry)];
    if (verdict < 0) verdict = PrimitiveKeepsHeading(pr, hc) ? 1 : 0;
    return verdict != 0;
  }

  void Clear() {
    rows_.clear();
    last_row_ = nullptr;
  }
  std::size_t rows() const { return rows_.size(); }

 private:
  using State = std::array<std::uint64_t, 6>;
  using Context = std::array<std::uint64_t, 9>;
  struct StateHash {
    std::size_t operator()(const State& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      for (std::uint64_t w : k) h = (h ^ w) * 0x100000001b3ULL + (h >> 29);
      return static_cast<std::size_t>(h);
    }
  };
  static std::uint64_t Bits(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  }

  Context context_{};
  std::unordered_map<State, std::vector<std::int8_t>, StateHash> rows_;
  State last_state_{};
  std::vector<std::int8_t>* last_row_ = nullptr;  // rows_' nodes are stable across inserts
};

}  // namespace quadloop::planner

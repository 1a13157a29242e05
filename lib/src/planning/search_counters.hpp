#pragma once
// What a planner counts while it simulates controllers, per thread; merged and turned into
// SearchStatistics at the end. Shared by every planner behind the Planner interface, so their
// result files count alike.

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/planning/planner.hpp"

namespace dcgplan::planning {

// A time that has not come yet (no solution, no first plan), as the statistics report it.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SearchCounters {
  struct PairCounts {
    std::array<std::int32_t, control::kNumOutcomes> outcomes{};
    std::int64_t control_steps = 0;
  };

  std::int64_t iterations = 0, controllers = 0, control_steps = 0, qp_solves = 0, distance_queries = 0;
  std::int64_t targets_drawn = 0, targets_rejected = 0;
  double qp_time_s = 0.0;
  std::array<std::int64_t, control::kNumOutcomes> outcomes{};
  std::map<std::pair<int, int>, PairCounts> by_mode_pair;  // (mode at the start, target mode)

  void countVerifyFailure(int from_mode, int to_mode) {
    constexpr auto kFailed = static_cast<std::size_t>(control::Outcome::kVerifyFailed);
    ++by_mode_pair[{from_mode, to_mode}].outcomes[kFailed];
    ++outcomes[kFailed];
  }
  void add(const control::SimulationResult& r, int from_mode, int to_mode) {
    PairCounts& pair = by_mode_pair[{from_mode, to_mode}];
    ++at(pair.outcomes, r.outcome);
    pair.control_steps += r.statistics.control_steps;
    ++controllers;
    control_steps += r.statistics.control_steps;
    qp_solves += r.statistics.qp_solves;
    qp_time_s += r.statistics.qp_time_s;
    distance_queries += r.statistics.distance_queries;
    ++at(outcomes, r.outcome);
  }
  void merge(const SearchCounters& o) {
    iterations += o.iterations, controllers += o.controllers, control_steps += o.control_steps;
    qp_solves += o.qp_solves, distance_queries += o.distance_queries, qp_time_s += o.qp_time_s;
    targets_drawn += o.targets_drawn, targets_rejected += o.targets_rejected;
    for (std::size_t i = 0; i < outcomes.size(); ++i) outcomes[i] += o.outcomes[i];
    for (const auto& [pair, counts] : o.by_mode_pair) {
      PairCounts& into = by_mode_pair[pair];
      for (std::size_t i = 0; i < counts.outcomes.size(); ++i) into.outcomes[i] += counts.outcomes[i];
      into.control_steps += counts.control_steps;
    }
  }
  // The counts of `statistics` (its times and tree size are the planner's to set).
  void fill(SearchStatistics& statistics) const {
    statistics.iterations = iterations;
    statistics.controllers_simulated = controllers;
    statistics.control_steps = control_steps;
    statistics.qp_solves = qp_solves;
    statistics.qp_time_s = qp_time_s;
    statistics.distance_queries = distance_queries;
    statistics.random_targets_sampled = targets_drawn;
    statistics.random_targets_rejected = targets_rejected;
    statistics.outcomes = outcomes;
    statistics.mode_pairs.clear();
    for (const auto& [pair, counts] : by_mode_pair)
      statistics.mode_pairs.push_back({pair.first, pair.second, counts.outcomes, counts.control_steps});
  }
};

}  // namespace dcgplan::planning

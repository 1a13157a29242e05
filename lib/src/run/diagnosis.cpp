// The diagnosis of a run without a plan, from the outcome counts per mode pair.
#include "dcgplan/run/diagnosis.hpp"
#include "dcgplan/core/index.hpp"

#include <fmt/core.h>
#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace dcgplan::run {

namespace {

// What a transition does, in words: "A grasping the cube from table", "the hand-over from A to
// B", "A placing the cube on shelf".
std::string transitionWords(const ModeGraph& graph, int from, int to) {
  const Support& a = graph.supportOf(from);
  const Support& b = graph.supportOf(to);
  if (a.kind == SupportKind::kSurface) return b.name + " grasping the cube from " + a.name;
  if (b.kind == SupportKind::kGripper) return "the hand-over from " + a.name + " to " + b.name;
  return a.name + " placing the cube on " + b.name;
}

// How a transition's attempts ended, explained for the robot that acts (the one taking the cube,
// or the one putting it down).
std::string explain(const std::string& outcome, const std::string& robot) {
  if (outcome == "unreachable")
    return "could not reach a grasp pose (inverse kinematics found none): the cube may be too close to " + robot +
           "'s base or too far from it, or in a pose its wrist cannot take";
  if (outcome == "no_grasp")
    return "found no grasp whose finger faces are free for this step (the surface or the other gripper covers them)";
  if (outcome == "hopeless")
    return "stopped getting closer to the target (the approach is blocked, or the target is at the edge of " + robot +
           "'s reach)";
  if (outcome == "collision") return "ended in a collision";
  if (outcome == "infeasible_qp") return "found no motion that keeps every constraint (the bounds conflict)";
  if (outcome == "cube_lost") return "lost the cube off its surface (e.g. at the end of the belt)";
  if (outcome == "limit") return "could not keep a joint within its limits";
  if (outcome == "timeout") return "ran out of the controller's horizon";
  if (outcome == "verify_failed") return "led to plans the verifier refused";
  return "ended as " + outcome;
}

std::string percent(std::int64_t part, std::int64_t whole) {
  const std::int64_t p = whole > 0 ? (100 * part + whole / 2) / whole : 0;
  return (p == 0 && part > 0 ? std::string("<1") : std::to_string(p)) + " %";
}

}  // namespace

std::string diagnoseNoPlan(const control::System& system, const RunStatistics& s) {
  const ModeGraph& graph = system.graph();
  const std::vector<int>& distance = system.modeDistanceToGoal();
  const auto column = [&](const std::string& name) {
    const auto it = std::find(s.outcome_names.begin(), s.outcome_names.end(), name);
    return it == s.outcome_names.end() ? -1 : static_cast<int>(it - s.outcome_names.begin());
  };
  const int switched = column("switched");
  // Attempts and their outcomes per transition (rows of random controllers have from == to).
  std::map<std::pair<int, int>, Eigen::Index> row_of;
  std::set<int> reached{system.startMode()};
  for (std::size_t i = 0; i < s.mode_pair_from.size(); ++i) {
    const int from = s.mode_pair_from[i], to = s.mode_pair_to[i];
    if (from == to) continue;
    row_of[{from, to}] = static_cast<Eigen::Index>(i);
    if (switched >= 0 && s.mode_pair_outcomes(static_cast<Eigen::Index>(i), switched) > 0) reached.insert(to);
  }
  const auto attempts = [&](int from, int to) -> std::int64_t {
    const auto it = row_of.find({from, to});
    return it == row_of.end() ? 0 : s.mode_pair_outcomes.row(it->second).cast<std::int64_t>().sum();
  };
  // Attempts that got under way: a grasp that covers the face to put down (no_grasp) says nothing
  // of the placement itself.
  const int no_grasp = column("no_grasp");
  const auto tried = [&](int from, int to) -> std::int64_t {
    const auto it = row_of.find({from, to});
    return attempts(from, to) - (it == row_of.end() || no_grasp < 0 ? 0 : s.mode_pair_outcomes(it->second, no_grasp));
  };

  std::string names;
  for (int m : reached) names += (names.empty() ? "" : ", ") + graph.mode(m).name;
  std::string out = fmt::format("the cube reached {} of {} modes ({})", reached.size(), graph.numModes(), names);
  if (at(distance, system.startMode()) < 0)
    return out + "; no route of the mode graph leads from the start to a goal mode (dcgplan modes shows the graph)";

  // The step to report: the last one (a placement into a goal mode from a reached grasp) when
  // some was tried, the one whose attempts got under way most often (then the one tried most); else the first step of a
  // shortest route to the goal that never succeeded: from the reached mode closest to the goal, the step one mode
  // closer, among ties the one tried most. A goal mode reached (the start, or a placement outside the region) is not
  // the goal: the cube must also be put down inside the region.
  const std::vector<int>& goals = system.goalModes();
  const auto is_goal = [&](int m) { return std::find(goals.begin(), goals.end(), m) != goals.end(); };
  int from = -1, to = -1;
  bool last_step = false;
  for (const int m : reached)
    for (const int g : graph.neighbours(m))
      if (is_goal(g) && graph.isGrasp(m) &&
          (from < 0 || std::pair(tried(m, g), attempts(m, g)) > std::pair(tried(from, to), attempts(from, to))))
        from = m, to = g, last_step = true;
  // Switches still needed from a reached mode: a goal mode reached outside the region (d = 0) must
  // be left and entered again, a grasp and a placement.
  const auto still_needed = [&](int m) { return at(distance, m) == 0 ? 2 : at(distance, m); };
  if (from < 0)
    for (const int m : reached) {
      const int d = still_needed(m);
      for (const int n : graph.neighbours(m)) {
        if (at(distance, n) != d - 1 || reached.count(n)) continue;
        const bool closer = from < 0 || d < still_needed(from);
        const bool tie = from >= 0 && d == still_needed(from);
        if (closer || (tie && attempts(m, n) > attempts(from, to))) from = m, to = n;
      }
    }
  if (from < 0) return out;
  const Support& acting = graph.supportOf(graph.isGrasp(from) && !graph.isGrasp(to) ? from : to);
  out +=
      fmt::format("{}{} ({} -> {}){}",
                  last_step ? "; the cube was never put down inside the goal region. The last step, "
                            : "; the first step of the shortest route to the goal that never succeeded is ",
                  transitionWords(graph, from, to), graph.mode(from).name, graph.mode(to).name, last_step ? "," : "");
  const std::int64_t total = attempts(from, to);
  if (total == 0) {
    return out + fmt::format("{} never tried (the search did not expand a node of {} into it before the run ended)",
                             last_step ? " was" : ":", graph.mode(from).name);
  }
  const Eigen::Index row = row_of.at({from, to});
  std::vector<std::pair<std::int64_t, std::size_t>> ranked;
  for (std::size_t c = 0; c < s.outcome_names.size(); ++c)
    if (const std::int64_t n = s.mode_pair_outcomes(row, static_cast<Eigen::Index>(c)); n > 0)
      ranked.emplace_back(n, c);
  std::sort(ranked.rbegin(), ranked.rend());
  out += fmt::format("{} in {} attempt{} as follows:", last_step ? " ended" : ":", total, total == 1 ? "" : "s");
  for (std::size_t i = 0; i < std::min<std::size_t>(3, ranked.size()); ++i) {
    const std::string& outcome = s.outcome_names[ranked[i].second];
    const std::string words = outcome == "switched"
                                  ? "put the cube down on " + graph.supportOf(to).name + " outside the goal region"
                                  : explain(outcome, acting.name);
    out += fmt::format("{} {} {} ({})", i ? ";" : "", percent(ranked[i].first, total), words, outcome);
  }
  return out;
}

}  // namespace dcgplan::run

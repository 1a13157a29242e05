// `dcgplan info OUT.h5 [--csv|--json]`: summary of a result file.
//
// --csv prints one header line and one row with these columns, in this order (stable; see
// docs/result-format.md): scenario, seed, threads, status, planning_time_s, execution_time_s,
// first_solution_time_s, iterations, tree_nodes, controllers_simulated, control_steps, qp_solves,
// qp_time_s, distance_queries, plan_controllers, dcgplan_version, file, first_execution_time_s,
// route_bound_s (the last two added in 0.2, after the others so that positional readers still work),
// max_torque_ratio (0.3), dcgplan_commit, preset, settings (the run's provenance: the build's
// commit, the planner preset, the settings that differ from the preset's).
// --json prints the same as one object (NaN as null) plus "outcomes" {cause: count} and
// "torque_ratios" {robot: largest |τ|/τ_max, null when not computed}.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <variant>

#include "command.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/verify/route_bound.hpp"
#include "dcgplan/verify/torques.hpp"

namespace dcgplan::app {

namespace {

using Value = std::variant<std::string, std::int64_t, std::uint64_t, double>;

// `peaks`: the trajectory's torque peaks (verify::torquePeaksOrNone), computed once per command.
std::vector<std::pair<std::string, Value>> summaryFields(const ResultFile& r, const std::string& file,
                                                         const std::vector<verify::RobotTorques>& peaks) {
  const RunStatistics& s = r.result;
  return {
      {"scenario", r.info.scenario_name},
      {"seed", r.info.seed},
      {"threads", std::int64_t{r.info.threads}},
      {"status", s.status},
      {"planning_time_s", s.planning_time_s},
      {"execution_time_s", s.execution_time_s},
      {"first_solution_time_s", s.first_solution_time_s},
      {"iterations", s.iterations},
      {"tree_nodes", s.tree_nodes},
      {"controllers_simulated", s.controllers_simulated},
      {"control_steps", s.control_steps},
      {"qp_solves", s.qp_solves},
      {"qp_time_s", s.qp_time_s},
      {"distance_queries", s.distance_queries},
      {"plan_controllers", static_cast<std::int64_t>(r.plan.kind.size())},
      {"dcgplan_version", r.info.dcgplan_version},
      {"file", file},
      {"first_execution_time_s", s.first_execution_time_s},
      {"route_bound_s", verify::routeBoundOrNone(r).seconds},
      {"max_torque_ratio", verify::maxTorqueRatio(peaks)},
      {"dcgplan_commit", r.info.dcgplan_commit},
      {"preset", r.info.preset},
      {"settings", r.info.settings},
  };
}

// Shortest text that reads back as the same double; nan, inf, -inf for the special values.
std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csvValue(const Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>)
          return csvField(x);
        else if constexpr (std::is_same_v<T, double>)
          return shortest(x);
        else
          return std::to_string(x);
      },
      v);
}

void printCsv(const ResultFile& r, const std::string& file) {
  const auto fields = summaryFields(r, file, verify::torquePeaksOrNone(r));
  std::string header, row;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) {
      header += ',';
      row += ',';
    }
    header += fields[i].first;
    row += csvValue(fields[i].second);
  }
  std::cout << header << '\n' << row << '\n';
}

void printJson(const ResultFile& r, const std::string& file) {
  nlohmann::ordered_json out;
  const std::vector<verify::RobotTorques> peaks = verify::torquePeaksOrNone(r);
  for (const auto& field : summaryFields(r, file, peaks)) {
    const std::string& key = field.first;  // a named variable: clang 14 cannot capture a binding
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, double>) {
            if (std::isfinite(x))
              out[key] = x;
            else
              out[key] = nullptr;
          } else {
            out[key] = x;
          }
        },
        field.second);
  }
  nlohmann::ordered_json outcomes = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < r.result.outcome_names.size(); ++i)
    outcomes[r.result.outcome_names[i]] = r.result.outcome_counts[i];
  out["outcomes"] = outcomes;
  out["diagnosis"] = r.result.diagnosis;
  // Where the search got nearest the goal, without a plan: mode, time and cost to go per node.
  nlohmann::ordered_json closest = nlohmann::ordered_json::array();
  if (r.closest)
    for (std::size_t k = 0; k < r.closest->mode.size(); ++k)
      closest.push_back(
          {{"mode", at(r.modes.name, r.closest->mode[k])},
           {"t", r.closest->t[static_cast<Eigen::Index>(k)]},
           {"cost_to_go", r.closest->cost_to_go.size()
                              ? nlohmann::ordered_json(r.closest->cost_to_go[static_cast<Eigen::Index>(k)])
                              : nullptr}});
  out["closest"] = closest;
  nlohmann::ordered_json torques = nlohmann::ordered_json::object();
  for (const verify::RobotTorques& robot : peaks)
    torques[robot.robot] = robot.computed ? nlohmann::ordered_json(robot.maxRatio()) : nullptr;
  out["torque_ratios"] = torques;
  if (r.execution) {  // a trial of dcgplan execute
    const ExecutionData& e = *r.execution;
    out["execution"] = {
        {"plan_file", e.plan_file},
        {"mode", e.mode},
        {"replan", e.replan},
        {"trial", e.trial},
        {"seed", e.seed},
        {"outcome", e.outcome},
        {"detail", e.detail},
        {"replans", e.replans},
        {"replanning_time_s", e.replanning_time_s},
        {"perturbation", e.perturbation},
        {"cube_offset", {e.cube_offset.x(), e.cube_offset.y()}},
        {"cube_yaw", e.cube_yaw},
        {"belt_factor", e.belt_factor},
        {"start_offset", std::vector<double>(e.start_offset.data(), e.start_offset.data() + e.start_offset.size())},
        {"redraws", e.redraws}};
  }
  std::cout << out.dump(2) << '\n';
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  return fmt::format("{:.{}f}", v, digits);
}

std::string modeName(const ResultFile& r, std::int32_t m) {
  if (m >= 0 && static_cast<std::size_t>(m) < r.modes.name.size()) return at(r.modes.name, m);
  return "#" + std::to_string(m);
}

// The mode pairs whose controllers cost the most simulations, with how they ended: where a
// planner spends its effort, and on what kind of failure.
void printBusiestModePairs(std::ostream& o, const ResultFile& r) {
  const RunStatistics& s = r.result;
  const auto rows = s.mode_pair_outcomes.rows();
  if (rows == 0) return;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(rows));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return s.mode_pair_outcomes.row(a).sum() > s.mode_pair_outcomes.row(b).sum();
  });
  o << "  busiest mode pairs (controllers simulated, then their most frequent outcomes):\n";
  for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k) {
    const Eigen::Index i = order[k];
    const std::string pair = modeName(r, at(s.mode_pair_from, i)) + " -> " + modeName(r, at(s.mode_pair_to, i));
    o << "    " << std::left << std::setw(24) << pair << std::right << std::setw(7) << s.mode_pair_outcomes.row(i).sum()
      << "  ";
    std::vector<std::pair<std::int32_t, std::size_t>> outcomes;
    for (std::size_t c = 0; c < s.outcome_names.size(); ++c)
      if (s.mode_pair_outcomes(i, static_cast<Eigen::Index>(c)) > 0)
        outcomes.emplace_back(s.mode_pair_outcomes(i, static_cast<Eigen::Index>(c)), c);
    std::sort(outcomes.rbegin(), outcomes.rend());
    for (std::size_t c = 0; c < std::min<std::size_t>(3, outcomes.size()); ++c)
      o << (c ? ", " : "") << s.outcome_names[outcomes[c].second] << " " << outcomes[c].first;
    o << "\n";
  }
}

// How fast the plan's contacts could be made at the joints' limits, beside when the plan makes them.
void printRouteBound(std::ostream& o, const verify::RouteBound& bound) {
  if (std::isnan(bound.seconds) || bound.contacts.empty()) return;
  std::string plan_times, earliest_times;
  for (const verify::RouteContact& c : bound.contacts) {
    plan_times += (plan_times.empty() ? "" : " / ") + fixed(c.plan_time, 2);
    earliest_times += (earliest_times.empty() ? "" : " / ") + fixed(c.earliest_time, 2);
  }
  o << "  bound:      " << fixed(bound.seconds, 3) << " s for this route at the joints' limits (contacts at "
    << earliest_times << " s; the plan's at " << plan_times << " s)\n";
}

// Where the run came from, how long it took and what it cost.
void printRunSummary(std::ostream& o, const ResultFile& r, const std::string& file) {
  const RunStatistics& s = r.result;
  o << file << ": " << r.info.scenario_name << ", status " << s.status << "\n";
  o << "  run:        planner " << r.info.planner << ", seed " << r.info.seed << ", " << r.info.threads << " thread"
    << (r.info.threads == 1 ? "" : "s") << ", dcgplan " << r.info.dcgplan_version
    << (r.info.dcgplan_commit.empty() ? "" : " (" + r.info.dcgplan_commit + ")") << ", created " << r.info.created_utc
    << "\n";
  if (!r.info.preset.empty())
    o << "  settings:   preset " << r.info.preset
      << (r.info.settings.empty() ? ", nothing else changed" : ", and " + r.info.settings) << "\n";
  if (!r.info.command_line.empty()) o << "  command:    " << r.info.command_line << "\n";
  o << "  planning:   " << fixed(s.planning_time_s, 3) << " s (first solution at " << fixed(s.first_solution_time_s, 3)
    << " s)\n";
  o << "  execution:  " << fixed(s.execution_time_s, 3) << " s";
  if (!std::isnan(s.first_execution_time_s)) o << " (first plan: " << fixed(s.first_execution_time_s, 3) << " s)";
  o << "\n";
  printRouteBound(o, verify::routeBoundOrNone(r));
  std::string why;
  const std::vector<verify::RobotTorques> peaks = verify::torquePeaksOrNone(r, &why);
  if (!why.empty()) o << "  torques:    not computed, the stored robots cannot be rebuilt here: " << why << "\n";
  for (const verify::RobotTorques& robot : peaks) {
    o << "  torques:    " << robot.robot << ": ";
    const auto peak = std::max_element(robot.joints.begin(), robot.joints.end(),
                                       [](const auto& a, const auto& b) { return a.ratio < b.ratio; });
    if (!robot.computed || peak == robot.joints.end())
      o << "not computed, " << robot.reason << "\n";
    else
      o << "at most " << fixed(peak->ratio, 2) << " of the effort limit (" << peak->joint << ", "
        << fixed(peak->torque, 1) << " of " << fixed(peak->limit, 1) << " N m at t = " << fixed(peak->t, 3) << " s)\n";
  }
  o << "  search:     " << s.iterations << " iterations, " << s.tree_nodes << " tree nodes, " << s.controllers_simulated
    << " controllers simulated, " << s.control_steps << " control steps\n";
  o << "  cost:       " << s.qp_solves << " QP solves (" << fixed(s.qp_time_s, 3) << " s), " << s.distance_queries
    << " distance queries\n";
  if (s.random_targets_sampled > 0)
    o << "  targets:    " << s.random_targets_sampled << " uniform random targets drawn, " << s.random_targets_rejected
      << " refused as violating their mode ("
      << fixed(100.0 * static_cast<double>(s.random_targets_rejected) / static_cast<double>(s.random_targets_sampled),
               1)
      << "%)\n";
}

// How the simulated controllers ended: a count, a percentage and a bar per outcome.
void printOutcomes(std::ostream& o, const RunStatistics& s) {
  if (s.outcome_names.empty()) return;
  std::int64_t total = 0;
  for (std::int64_t c : s.outcome_counts) total += c;
  std::size_t width = 0;
  for (const std::string& n : s.outcome_names) width = std::max(width, n.size());
  o << "  outcomes of the simulated controllers (" << total << "):\n";
  for (std::size_t i = 0; i < s.outcome_names.size(); ++i) {
    const std::int64_t c = s.outcome_counts[i];
    const int bar =
        total > 0 ? static_cast<int>(std::lround(40.0 * static_cast<double>(c) / static_cast<double>(total))) : 0;
    o << "    " << std::left << std::setw(static_cast<int>(width)) << s.outcome_names[i] << std::right << std::setw(10)
      << c << std::setw(7) << fixed(total > 0 ? 100.0 * static_cast<double>(c) / static_cast<double>(total) : 0.0, 1)
      << "%  " << std::string(static_cast<std::size_t>(bar), '#') << "\n";
  }
}

// The executed trajectory's extent and the modes it passes through, each with its time span.
void printTrajectory(std::ostream& o, const ResultFile& r) {
  const TrajectoryData& tr = r.trajectory;
  if (tr.size() == 0) {
    o << "  trajectory: none\n";
    return;
  }
  o << "  trajectory: " << tr.size() << " samples, " << tr.joint_names.size() << " joints, t = " << fixed(tr.t[0], 3)
    << " .. " << fixed(tr.t[tr.t.size() - 1], 3) << " s\n";
  o << "  mode sequence:";
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= tr.size(); ++k) {
    if (k < tr.size() && tr.mode[k] == tr.mode[begin]) continue;
    const double t0 = tr.t[static_cast<Eigen::Index>(begin)];
    const double t1 = tr.t[static_cast<Eigen::Index>(k - 1)];
    o << (begin == 0 ? " " : " -> ") << modeName(r, tr.mode[begin]) << " [" << fixed(t0, 2) << "-" << fixed(t1, 2)
      << " s]";
    begin = k;
  }
  o << "\n";
}

// The plan's controllers as a table, its mode columns as wide as the longest mode name.
void printPlan(std::ostream& o, const ResultFile& r) {
  const PlanData& p = r.plan;
  if (p.kind.empty()) {
    o << "  plan: none\n";
    return;
  }
  std::size_t width = 4;
  for (std::size_t i = 0; i < p.kind.size(); ++i)
    width = std::max({width, modeName(r, p.from_mode[i]).size(), modeName(r, p.to_mode[i]).size()});
  const int w = static_cast<int>(width) + 2;
  o << "  plan: " << p.kind.size() << " controllers\n";
  o << "    " << std::right << std::setw(4) << "#"
    << "  " << std::left << std::setw(12) << "kind" << std::setw(w) << "from" << std::setw(w) << "to" << std::right
    << std::setw(10) << "t_start" << std::setw(10) << "t_end"
    << "\n";
  for (std::size_t i = 0; i < p.kind.size(); ++i) {
    o << "    " << std::right << std::setw(4) << i << "  " << std::left << std::setw(12) << p.kind[i] << std::setw(w)
      << modeName(r, p.from_mode[i]) << std::setw(w) << modeName(r, p.to_mode[i]) << std::right << std::setw(10)
      << fixed(p.t_start[static_cast<Eigen::Index>(i)], 3) << std::setw(10)
      << fixed(p.t_end[static_cast<Eigen::Index>(i)], 3) << "\n";
  }
}

// A trial of dcgplan execute: which plan, the world drawn, how it ended.
void printExecution(std::ostream& o, const ExecutionData& e) {
  o << "  execution trial " << e.trial << " (seed " << e.seed << ") of " << e.plan_file << ", " << e.mode
    << (e.replan ? " with replanning" : "") << ": " << e.outcome << (e.detail.empty() ? "" : " (" + e.detail + ")")
    << "\n";
  o << "    perturb " << e.perturbation << "; drawn: cube moved (" << fixed(1000 * e.cube_offset.x(), 1) << ", "
    << fixed(1000 * e.cube_offset.y(), 1) << ") mm, turned " << fixed(e.cube_yaw * 180 / 3.14159265358979, 2)
    << " deg, belt x" << fixed(e.belt_factor, 3) << ", start offsets up to "
    << fixed(e.start_offset.size() ? e.start_offset.cwiseAbs().maxCoeff() : 0.0, 3) << " rad; " << e.redraws
    << " redraws, " << e.replans << " replans (" << fixed(e.replanning_time_s, 3) << " s)\n";
}

void printHuman(const ResultFile& r, const std::string& file) {
  std::ostream& o = std::cout;
  printRunSummary(o, r, file);
  if (r.execution) printExecution(o, *r.execution);
  if (!r.result.diagnosis.empty()) o << "  why no plan: " << r.result.diagnosis << "\n";
  if (r.closest && !r.closest->mode.empty()) {  // where the search got nearest the goal
    const TreeData& c = *r.closest;
    const Eigen::Vector3d cube = c.object_pose.row(0).head<3>().transpose();
    const Eigen::Vector3d goal = (r.world.goal_position_min + r.world.goal_position_max) / 2;
    o << "  nearest the goal: " << at(r.modes.name, c.mode[0]) << " at t = " << fixed(c.t[0], 2) << " s, the cube "
      << fixed((cube - goal).head<2>().norm(), 3) << " m from the goal's centre (" << c.mode.size()
      << " nodes in /closest; dcgplan view shows them)\n";
  }
  printOutcomes(o, r.result);
  printBusiestModePairs(o, r);
  printTrajectory(o, r);
  printPlan(o, r);
  if (r.tree) o << "  tree:       " << r.tree->parent.size() << " nodes stored\n";
}

}  // namespace

void addInfoCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("info", "Summarise a result file (status, times, counts, the plan)");
  struct Options {
    std::string file;
    bool csv = false;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("result", options->file, "Result file (HDF5) written by dcgplan run")->required();
  auto* csv =
      cmd->add_flag("--csv", options->csv,
                    "One CSV header line and one row: scenario, seed, threads, status, planning_time_s, "
                    "execution_time_s, first_solution_time_s, iterations, tree_nodes, controllers_simulated, "
                    "control_steps, qp_solves, qp_time_s, distance_queries, plan_controllers, dcgplan_version, file, "
                    "first_execution_time_s, route_bound_s, max_torque_ratio, dcgplan_commit, preset, settings");
  auto* json = cmd->add_flag(
      "--json", options->json,
      "The same fields as one JSON object, plus outcomes, torque_ratios, diagnosis (why a run found no plan; \"\" when "
      "it found one) and closest (without a plan: the nodes nearest the goal, their mode, t and cost_to_go)");
  csv->excludes(json);
  cmd->callback([&action, options] {
    action = [options] {
      return runReportingInputErrors([&] {
        const ResultFile result = readResultFile(options->file);
        if (options->csv)
          printCsv(result, options->file);
        else if (options->json)
          printJson(result, options->file);
        else
          printHuman(result, options->file);
        return int{kExitOk};
      });
    };
  });
}

}  // namespace dcgplan::app

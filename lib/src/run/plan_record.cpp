#include "dcgplan/run/plan_record.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dcgplan {

namespace {

RunStatistics statisticsOf(const planning::PlanOutcome& outcome) {
  const planning::SearchStatistics& from = outcome.statistics;
  RunStatistics s;
  s.status = planning::statusName(outcome.status);
  s.planning_time_s = from.planning_time_s;
  s.execution_time_s = from.execution_time_s;
  s.first_solution_time_s = from.first_solution_time_s;
  s.first_execution_time_s = from.first_execution_time_s;
  s.iterations = from.iterations;
  s.tree_nodes = from.tree_nodes;
  s.controllers_simulated = from.controllers_simulated;
  s.control_steps = from.control_steps;
  s.qp_solves = from.qp_solves;
  s.qp_time_s = from.qp_time_s;
  s.distance_queries = from.distance_queries;
  s.random_targets_sampled = from.random_targets_sampled;
  s.random_targets_rejected = from.random_targets_rejected;
  for (int i = 0; i < control::kNumOutcomes; ++i) {
    s.outcome_names.emplace_back(control::outcomeName(static_cast<control::Outcome>(i)));
    s.outcome_counts.push_back(at(from.outcomes, i));
  }
  s.mode_pair_outcomes.resize(static_cast<Eigen::Index>(from.mode_pairs.size()), control::kNumOutcomes);
  Eigen::Index row = 0;
  for (const planning::SearchStatistics::ModePair& pair : from.mode_pairs) {
    s.mode_pair_from.push_back(pair.from);
    s.mode_pair_to.push_back(pair.to);
    for (int i = 0; i < control::kNumOutcomes; ++i) s.mode_pair_outcomes(row, i) = at(pair.outcomes, i);
    s.mode_pair_steps.push_back(pair.control_steps);
    ++row;
  }
  return s;
}

PlanData planOf(const planning::PlannedPath* path, Eigen::Index joints) {
  PlanData plan;
  const auto K = path ? static_cast<Eigen::Index>(path->controllers.size()) : 0;
  plan.t_start.resize(K);
  plan.t_end.resize(K);
  plan.target_q.resize(K, joints);
  plan.duration.resize(K);
  for (Eigen::Index row = 0; row < K; ++row) {
    const planning::PlannedController& c = at(path->controllers, row);
    const bool random = c.controller.isRandom();
    plan.kind.emplace_back(random ? "random" : "transition");
    plan.from_mode.push_back(c.from_mode);
    plan.to_mode.push_back(c.to_mode);
    plan.t_start[row] = c.t_start;
    plan.t_end[row] = c.t_end;
    plan.duration[row] = c.controller.duration;
    if (random)
      plan.target_q.row(row) = c.controller.targetConfiguration().transpose();
    else
      plan.target_q.row(row).setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return plan;
}

TreeData treeOf(const std::vector<planning::TreeNode>& nodes, Eigen::Index joints) {
  TreeData tree;
  const auto n = static_cast<Eigen::Index>(nodes.size());
  tree.t.resize(n);
  tree.q.resize(n, joints);
  tree.object_pose.resize(n, 7);
  for (Eigen::Index i = 0; i < n; ++i) {
    const planning::TreeNode& node = at(nodes, i);
    tree.parent.push_back(node.parent);
    tree.mode.push_back(node.mode);
    tree.t[i] = node.t;
    tree.q.row(i) = node.q.transpose();
    tree.object_pose.row(i) = toPoseVector(node.object_pose).transpose();
  }
  if (std::none_of(nodes.begin(), nodes.end(),
                   [](const planning::TreeNode& node) { return std::isnan(node.cost_to_go); })) {
    tree.cost_to_go.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) tree.cost_to_go[i] = at(nodes, i).cost_to_go;
  }
  return tree;
}

ProgressData progressOf(const std::vector<planning::ProgressSample>& samples) {
  ProgressData progress;
  for (const planning::ProgressSample& p : samples) {
    progress.t_wall.push_back(p.t_wall);
    progress.tree_nodes.push_back(p.tree_nodes);
    progress.best_execution_time.push_back(p.best_execution_time);
  }
  return progress;
}

}  // namespace

std::vector<control::Controller> planControllers(const PlanData& plan) {
  std::vector<control::Controller> controllers;
  for (std::size_t k = 0; k < plan.kind.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    control::Controller c = plan.kind[k] == "random" ? control::Controller::random(plan.target_q.row(row).transpose())
                                                     : control::Controller::transition(plan.to_mode[k]);
    // Older files lack durations: a random motion then stops where the plan's did, wherever
    // it ended (the same motion when the world is the planned one).
    if (plan.duration.size() <= row) {
      if (c.isRandom()) c.duration = plan.t_end[row] - plan.t_start[row];
    } else {
      c.duration = plan.duration[row];
    }
    controllers.push_back(std::move(c));
  }
  return controllers;
}

TrajectoryData trajectoryOf(const planning::PlannedPath* path, const std::vector<std::string>& joint_names) {
  TrajectoryData t;
  t.joint_names = joint_names;
  const auto J = static_cast<Eigen::Index>(joint_names.size());
  const auto N = path ? static_cast<Eigen::Index>(path->samples.size()) : 0;
  t.resize(N, J);
  for (Eigen::Index i = 0; i < N; ++i) {
    const control::Sample& s = at(path->samples, i);
    t.t[i] = s.t;
    t.q.row(i) = s.q.transpose();
    t.qd.row(i) = s.qd.transpose();
    t.u.row(i) = s.u.transpose();
    t.object_pose.row(i) = s.object_pose.transpose();
    t.object_twist.row(i) = s.object_twist.transpose();
    at(t.mode, i) = s.mode;
  }
  return t;
}

void recordOutcome(const planning::PlanOutcome& outcome, const std::vector<std::string>& joint_names,
                   ResultFile& file) {
  const planning::PlannedPath* path = outcome.path ? &*outcome.path : nullptr;
  const auto J = static_cast<Eigen::Index>(joint_names.size());
  file.result = statisticsOf(outcome);
  file.trajectory = trajectoryOf(path, joint_names);
  file.plan = planOf(path, J);
  if (outcome.tree) file.tree = treeOf(*outcome.tree, J);
  if (!outcome.closest.empty()) file.closest = treeOf(outcome.closest, J);
  file.progress = progressOf(outcome.progress);
}

}  // namespace dcgplan

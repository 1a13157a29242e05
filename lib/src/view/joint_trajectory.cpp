// The plan as per-robot joint trajectories and gripper events.
#include "dcgplan/view/joint_trajectory.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "dcgplan/core/error.hpp"

namespace dcgplan::view {

namespace {

std::string number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string list(const Eigen::Ref<const Eigen::VectorXd>& values) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) out += (i ? ", " : "") + number(values[i]);
  return out + "]";
}

// A name for YAML and CSV: quoted when it holds anything but letters, digits and _-/.
std::string yamlName(const std::string& text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '/' || c == '.';
  });
  if (plain) return text;
  std::string out = "\"";
  for (char c : text) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

std::string modeName(const ResultFile& r, std::int32_t m) {
  return m >= 0 && static_cast<std::size_t>(m) < r.modes.name.size() ? at(r.modes.name, m) : "#" + std::to_string(m);
}

// The robot holding the object in a mode ("" on a surface): grasp modes' supports are robots.
std::string holderOf(const ResultFile& r, std::int32_t m) {
  if (m < 0 || static_cast<std::size_t>(m) >= r.modes.support.size()) return "";
  const std::string& support = at(r.modes.support, m);
  for (const RobotWorldData& robot : r.world.robots)
    if (robot.name == support) return support;
  return "";
}

}  // namespace

ResampledJoints resampleJoints(const TrajectoryData& tr, double rate) {
  ResampledJoints out;
  const Eigen::Index n = tr.t.size(), joints = tr.q.cols();
  if (n == 0) return out;
  const double start = tr.t[0], end = tr.t[n - 1];
  std::vector<double> times;
  if (rate <= 0) {
    times.assign(tr.t.data(), tr.t.data() + n);
  } else {
    const auto steps = static_cast<Eigen::Index>(std::floor((end - start) * rate + 1e-9));
    for (Eigen::Index i = 0; i <= steps; ++i) times.push_back(start + static_cast<double>(i) / rate);
    if (end - times.back() > 1e-9) times.push_back(end);
  }
  const auto m = static_cast<Eigen::Index>(times.size());
  out.t.resize(m);
  out.q.resize(m, joints);
  out.qd.resize(m, joints);
  out.qdd.setZero(m, joints);
  Eigen::Index k = 0;  // the plan's interval [t[k], t[k+1]) holding the time (never empty: equal times are passed)
  for (Eigen::Index i = 0; i < m; ++i) {
    const double t = at(times, i);
    while (k + 1 < n - 1 && tr.t[k + 1] <= t) ++k;
    out.t[i] = t;
    if (n == 1 || t >= end) {  // the last sample: at rest where the plan ends
      out.q.row(i) = tr.q.row(n - 1);
      out.qd.row(i) = tr.qd.row(n - 1);
      if (n > 1 && tr.t[n - 1] > tr.t[n - 2])
        out.qdd.row(i) = (tr.qd.row(n - 1) - tr.qd.row(n - 2)) / (tr.t[n - 1] - tr.t[n - 2]);
      continue;
    }
    const double dt = tr.t[k + 1] - tr.t[k], tau = t - tr.t[k];
    const Eigen::RowVectorXd a = (tr.qd.row(k + 1) - tr.qd.row(k)) / dt;
    out.q.row(i) = tr.q.row(k) + tr.qd.row(k) * tau + 0.5 * a * tau * tau;
    out.qd.row(i) = tr.qd.row(k) + a * tau;
    out.qdd.row(i) = a;
  }
  return out;
}

std::vector<GripperEvent> gripperEvents(const ResultFile& r) {
  std::vector<GripperEvent> events;
  const TrajectoryData& tr = r.trajectory;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    if (tr.mode[k] == tr.mode[k - 1]) continue;
    const std::string before = holderOf(r, tr.mode[k - 1]), after = holderOf(r, tr.mode[k]);
    const double t = tr.t[static_cast<Eigen::Index>(k)];
    // In a hand-over the taker grasps first: the two events at the same time, grasp listed first.
    if (!after.empty() && after != before)
      events.push_back({t, after, "grasp", modeName(r, tr.mode[k - 1]), modeName(r, tr.mode[k])});
    if (!before.empty() && before != after)
      events.push_back({t, before, "release", modeName(r, tr.mode[k - 1]), modeName(r, tr.mode[k])});
  }
  return events;
}

std::vector<std::pair<std::string, std::string>> jointTrajectoryFiles(const ResultFile& r, double rate) {
  const TrajectoryData& tr = r.trajectory;
  if (tr.size() == 0)
    throw InputError(Diagnostic{"/trajectory", 0, 0, "",
                                "the result holds no trajectory to export (status " + r.result.status + ")"});
  const ResampledJoints s = resampleJoints(tr, rate);
  std::vector<std::pair<std::string, std::string>> files;
  for (const RobotWorldData& robot : r.world.robots) {
    std::vector<Eigen::Index> columns;  // this robot's joints in the trajectory
    std::vector<std::string> names;     // as in its URDF
    for (std::size_t c = 0; c < tr.joint_names.size(); ++c)
      if (tr.joint_names[c].rfind(robot.name + "/", 0) == 0) {
        columns.push_back(static_cast<Eigen::Index>(c));
        names.push_back(tr.joint_names[c].substr(robot.name.size() + 1));
      }
    const auto row = [&](const Eigen::MatrixXd& m, Eigen::Index i) {
      Eigen::VectorXd v(static_cast<Eigen::Index>(columns.size()));
      for (std::size_t j = 0; j < columns.size(); ++j) v[static_cast<Eigen::Index>(j)] = m(i, columns[j]);
      return v;
    };
    std::string yaml = "# trajectory_msgs/JointTrajectory of robot " + robot.name + " (" + r.info.scenario_name +
                       "; dcgplan export --joint-trajectory)\nheader:\n  frame_id: \"\"\njoint_names: [";
    std::string csv = "t";
    for (std::size_t j = 0; j < names.size(); ++j) yaml += (j ? ", " : "") + yamlName(names[j]);
    for (const char* what : {"q", "qd", "qdd"})
      for (const std::string& name : names) csv += "," + std::string(what) + "/" + name;
    yaml += "]\npoints:\n";
    csv += "\n";
    for (Eigen::Index i = 0; i < s.t.size(); ++i) {
      const double t = s.t[i] - s.t[0];
      auto sec = static_cast<long long>(std::floor(t));
      auto nanosec = static_cast<long long>(std::llround((t - static_cast<double>(sec)) * 1e9));
      if (nanosec >= 1000000000) ++sec, nanosec -= 1000000000;
      yaml += "  - positions: " + list(row(s.q, i)) + "\n    velocities: " + list(row(s.qd, i)) +
              "\n    accelerations: " + list(row(s.qdd, i)) + "\n    time_from_start: {sec: " + std::to_string(sec) +
              ", nanosec: " + std::to_string(nanosec) + "}\n";
      csv += number(t);
      for (const Eigen::MatrixXd* m : {&s.q, &s.qd, &s.qdd})
        for (const Eigen::Index c : columns) csv += "," + number((*m)(i, c));
      csv += "\n";
    }
    files.emplace_back(robot.name + ".yaml", yaml);
    files.emplace_back(robot.name + ".csv", csv);
  }
  std::string yaml =
      "# When a gripper grasps or releases the object (dcgplan export --joint-trajectory); t from the start\nevents:\n";
  std::string csv = "t,robot,event,from_mode,to_mode\n";
  const double t0 = tr.t[0];
  const std::vector<GripperEvent> events = gripperEvents(r);
  for (const GripperEvent& e : events) {
    yaml += "  - {t: " + number(e.t - t0) + ", robot: " + yamlName(e.robot) + ", event: " + e.event +
            ", from_mode: \"" + e.from_mode + "\", to_mode: \"" + e.to_mode + "\"}\n";
    csv += number(e.t - t0) + "," + e.robot + "," + e.event + "," + e.from_mode + "," + e.to_mode + "\n";
  }
  if (events.empty()) yaml = yaml.substr(0, yaml.size() - 1) + " []\n";
  files.emplace_back("gripper_events.yaml", yaml);
  files.emplace_back("gripper_events.csv", csv);
  return files;
}

}  // namespace dcgplan::view

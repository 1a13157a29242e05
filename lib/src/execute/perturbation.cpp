// The differences between a plan's world and the true world (--perturb NAME=SIZE): their names,
// their distributions and the true scenario they make.
#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <numbers>

#include "dcgplan/core/error.hpp"
#include "dcgplan/execute/execute.hpp"

namespace dcgplan::execute {

namespace {

constexpr std::pair<const char*, double Perturbation::*> kSizes[] = {
    {"cube_position", &Perturbation::cube_position},
    {"cube_yaw", &Perturbation::cube_yaw},
    {"belt_speed", &Perturbation::belt_speed},
    {"start_q", &Perturbation::start_q},
    {"sensing", &Perturbation::sensing},
};

[[noreturn]] void refuse(const std::string& message) { throw InputError(Diagnostic{"", 0, 0, "perturb", message}); }

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

const std::vector<std::string>& perturbationNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, member] : kSizes) n.emplace_back(name);
    return n;
  }();
  return names;
}

void setPerturbation(std::string_view assignment, Perturbation& perturbation) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string_view::npos) refuse("expected NAME=SIZE, got '" + std::string(assignment) + "'");
  const std::string_view name = assignment.substr(0, equals), size = assignment.substr(equals + 1);
  for (const auto& [known, member] : kSizes) {
    if (name != known) continue;
    double value = 0.0;
    const auto [end, error] = std::from_chars(size.data(), size.data() + size.size(), value);
    if (error != std::errc() || end != size.data() + size.size() || !std::isfinite(value))
      refuse(std::string(name) + ": the size must be a number, got '" + std::string(size) + "'");
    if (value < 0.0) refuse(std::string(name) + ": the size must not be negative, got " + std::string(size));
    perturbation.*member = value;
    return;
  }
  std::string offered;
  for (const std::string& n : perturbationNames()) offered += (offered.empty() ? "" : ", ") + n;
  refuse("unknown perturbation '" + std::string(name) + "' (offered: " + offered + ")");
}

std::string perturbationText(const Perturbation& perturbation) {
  std::string text;
  for (const auto& [name, member] : kSizes) {
    if (perturbation.*member == 0.0) continue;
    char number[32];
    const auto end = std::to_chars(number, number + sizeof number, perturbation.*member).ptr;
    if (!text.empty()) text += ' ';
    text.append(name).append("=").append(number, end);
  }
  return text.empty() ? "none" : text;
}

Draw drawPerturbation(const Perturbation& p, int joints, std::mt19937_64& rng) {
  Draw draw;
  if (p.cube_position > 0.0) {  // uniform over the disc: the radius goes with the square root
    const double radius = p.cube_position * std::sqrt(uniform(rng, 0.0, 1.0));
    const double angle = uniform(rng, 0.0, 2.0 * std::numbers::pi);
    draw.cube_offset = radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  if (p.cube_yaw > 0.0) draw.cube_yaw = uniform(rng, -p.cube_yaw, p.cube_yaw);
  if (p.belt_speed > 0.0) draw.belt_factor = uniform(rng, 1.0 - p.belt_speed, 1.0 + p.belt_speed);
  draw.start_offset = Eigen::VectorXd::Zero(joints);
  if (p.start_q > 0.0)
    for (int j = 0; j < joints; ++j) draw.start_offset[j] = uniform(rng, -p.start_q, p.start_q);
  if (p.sensing > 0.0) draw.sensing_seed = rng();
  return draw;
}

Scenario trueWorld(const Scenario& planned, const Draw& draw) {
  Scenario world = planned;
  if (const SurfaceSpec* support = planned.findSurface(planned.object.start_support)) {
    Pose& start = world.object.start_pose;
    const Eigen::Matrix3d axes = support->pose.linear();
    start.translation() += axes * Eigen::Vector3d(draw.cube_offset.x(), draw.cube_offset.y(), 0.0);
    start.linear() = Eigen::AngleAxisd(draw.cube_yaw, axes.col(2)).toRotationMatrix() * start.linear();
  }
  for (SurfaceSpec& surface : world.surfaces) surface.velocity *= draw.belt_factor;
  Eigen::Index offset = 0;
  for (RobotSpec& robot : world.robots) {
    const Eigen::Index n = robot.start.size();
    if (draw.start_offset.size() >= offset + n)
      robot.start = (robot.start + draw.start_offset.segment(offset, n))
                        .cwiseMax(robot.position_lower)
                        .cwiseMin(robot.position_upper);
    offset += n;
  }
  return world;
}

}  // namespace dcgplan::execute

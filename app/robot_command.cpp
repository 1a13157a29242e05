// `dcgplan robot URDF`: inspect a robot description (joint tree, limits, collision geometry, FK).
//
//   dcgplan robot URDF [--package-path DIR]... [--lock JOINT=VALUE]...
//   dcgplan robot URDF ... --tip LINK [--q v1,v2,...] [--json]
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::app {

namespace {

using namespace dcgplan::kinematics;

struct RobotOptions {
  std::string urdf;
  std::vector<std::string> package_paths;
  std::vector<std::string> locks;  // JOINT=VALUE
  std::string tip;
  std::string q;  // v1,v2,... (parsed here, so a value list never swallows the URDF argument)
  bool json = false;
};

std::string vec(const Eigen::Vector3d& v) {
  return formatNumber(v.x()) + " " + formatNumber(v.y()) + " " + formatNumber(v.z());
}

std::string originText(const Pose& pose) {
  const Eigen::Vector3d ypr = pose.linear().eulerAngles(2, 1, 0);
  std::string text = "xyz (" + vec(pose.translation()) + ")";
  if (!pose.linear().isIdentity(1e-12)) text += " rpy (" + vec(Eigen::Vector3d(ypr[2], ypr[1], ypr[0])) + ")";
  return text;
}

std::string geometryText(const Geometry& geometry) {
  struct Visitor {
    std::string operator()(const Box& b) const { return "box size (" + vec(b.size) + ")"; }
    std::string operator()(const Cylinder& c) const {
      return "cylinder radius " + formatNumber(c.radius) + " length " + formatNumber(c.length);
    }
    std::string operator()(const Sphere& s) const { return "sphere radius " + formatNumber(s.radius); }
    std::string operator()(const Mesh& m) const {
      std::string text = "mesh " + m.path.string();
      if (m.uri != m.path.string()) text += " (" + m.uri + ")";
      if (!m.scale.isOnes()) text += " scale (" + vec(m.scale) + ")";
      return text;
    }
  };
  return std::visit(Visitor{}, geometry);
}

ModelOptions modelOptions(const RobotOptions& options) {
  ModelOptions mo;
  for (const std::string& p : options.package_paths) mo.package_paths.emplace_back(p);
  for (const std::string& lock : options.locks) {
    const std::size_t eq = lock.find('=');
    double value = 0.0;
    bool ok = eq != std::string::npos && eq > 0;
    if (ok) {
      std::istringstream in(lock.substr(eq + 1));
      ok = static_cast<bool>(in >> value) && (in >> std::ws).eof();
    }
    if (!ok) throw InputError(Diagnostic{"", 0, 0, "--lock", "expected JOINT=VALUE, got '" + lock + "'"});
    mo.locked_joints[lock.substr(0, eq)] = value;
  }
  return mo;
}

void printTree(const KinematicModel& model, int link, int depth) {
  for (int j : model.link(link).child_joints) {
    const Joint& joint = model.joint(j);
    std::cout << std::string(static_cast<std::size_t>(2 * depth), ' ') << joint.name << " ("
              << jointTypeName(joint.type);
    if (joint.locked_value)
      std::cout << ", locked " << jointTypeName(joint.urdf_type) << " at " << formatNumber(*joint.locked_value);
    if (joint.movable()) std::cout << ", q[" << joint.q_index << "], axis " << vec(joint.axis);
    if (joint.isMimic())
      std::cout << ", mimics " << model.joint(joint.mimic_of).name << " x " << formatNumber(joint.multiplier) << " + "
                << formatNumber(joint.offset);
    std::cout << ") -> " << model.link(joint.child_link).name << "\n";
    printTree(model, joint.child_link, depth + 1);
  }
}

void printDescription(const KinematicModel& model) {
  std::cout << "robot '" << model.name() << "': " << model.numLinks() << " links, " << model.numJoints() << " joints, "
            << model.nq() << " coordinates in q\n";
  std::cout << "urdf: " << model.urdfPath().string() << "\n";
  double mass = 0.0;  // of the links that move
  for (const Link& link : model.links())
    if (link.inertial && link.rigid_root != model.link(model.rootLink()).rigid_root) mass += link.inertial->mass;
  if (model.hasInertia())
    std::cout << "inertials: every moving link has mass (" << formatNumber(mass)
              << " kg moving): torque limits possible\n\n";
  else
    std::cout << "inertials: missing for some moving link: no joint torques (controller.torque_limits off)\n\n";

  std::cout << "joint tree: joint (type, index in q, axis in the joint frame) -> child link\n";
  std::cout << "  " << model.link(model.rootLink()).name << "\n";
  printTree(model, model.rootLink(), 2);

  std::cout << "\nlimits of q (rad or m, rad/s or m/s, N m or N):\n";
  std::size_t width = 5;
  for (const std::string& name : model.jointNames()) width = std::max(width, name.size());
  const int w = static_cast<int>(width) + 2;
  std::cout << "  " << std::left << std::setw(4) << "q" << std::setw(w) << "joint" << std::setw(12) << "type"
            << std::setw(12) << "lower" << std::setw(12) << "upper" << std::setw(12) << "velocity"
            << "effort\n";
  for (int i = 0; i < model.nq(); ++i) {
    const Joint& joint = model.joint(at(model.coordinateJoints(), i));
    std::cout << "  " << std::setw(4) << i << std::setw(w) << joint.name << std::setw(12) << jointTypeName(joint.type)
              << std::setw(12) << formatNumber(model.positionLower()[i]) << std::setw(12)
              << formatNumber(model.positionUpper()[i]) << std::setw(12) << formatNumber(model.velocityLimit()[i])
              << formatNumber(model.effortLimit()[i]) << "\n";
  }
  std::cout << std::right;

  std::cout << "\ncollision geometry (origin in the link frame):\n";
  for (const Link& link : model.links()) {
    if (link.collisions.empty()) {
      std::cout << "  " << link.name << ": none\n";
      continue;
    }
    for (const CollisionShape& shape : link.collisions) {
      std::cout << "  " << link.name << ": " << geometryText(shape.geometry) << " at " << originText(shape.origin);
      if (!shape.name.empty()) std::cout << " [" << shape.name << "]";
      std::cout << "\n";
    }
  }
}

struct TipResult {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
  Matrix6Xd jacobian;
};

TipResult computeTip(const KinematicModel& model, int tip, const Eigen::VectorXd& q) {
  KinematicData data(model);
  forwardKinematics(model, data, q);
  TipResult r;
  const Pose& pose = data.linkPose(tip);
  r.position = pose.translation();
  r.orientation = Eigen::Quaterniond(pose.linear()).normalized();
  if (r.orientation.w() < 0) r.orientation.coeffs() *= -1.0;  // canonical sign: w >= 0
  r.jacobian.resize(6, model.nq());
  pointJacobian(model, data, tip, Eigen::Vector3d::Zero(), PointFrame::kLink, r.jacobian);
  return r;
}

void printTipJson(const std::string& tip, const Eigen::VectorXd& q, const TipResult& r) {
  nlohmann::ordered_json out;
  out["tip"] = tip;
  out["q"] = std::vector<double>(q.data(), q.data() + q.size());
  out["position"] = {r.position.x(), r.position.y(), r.position.z()};
  out["quaternion_wxyz"] = {r.orientation.w(), r.orientation.x(), r.orientation.y(), r.orientation.z()};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < 6; ++i) {
    std::vector<double> row(static_cast<std::size_t>(r.jacobian.cols()));
    for (Eigen::Index k = 0; k < r.jacobian.cols(); ++k) at(row, k) = r.jacobian(i, k);
    rows.push_back(row);
  }
  out["jacobian"] = rows;
  std::cout << out.dump() << "\n";
}

void printTipText(const KinematicModel& model, const std::string& tip, const Eigen::VectorXd& q, const TipResult& r) {
  std::cout << "tip '" << tip << "' with the base at identity, q = [";
  for (Eigen::Index i = 0; i < q.size(); ++i) std::cout << (i ? ", " : "") << formatNumber(q[i]);
  std::cout << "]\n";
  const Eigen::Quaterniond& o = r.orientation;
  std::cout << "position (x y z):         " << std::setprecision(9) << r.position.transpose() << "\n";
  std::cout << "quaternion (w x y z):     " << o.w() << " " << o.x() << " " << o.y() << " " << o.z() << "\n";
  std::cout << "jacobian (6 x " << model.nq() << "; rows vx vy vz wx wy wz; columns:";
  for (const std::string& name : model.jointNames()) std::cout << " " << name;
  std::cout << ")\n";
  const Eigen::IOFormat format(6, 0, "  ", "\n", "  ", "");
  const Matrix6Xd shown = r.jacobian.unaryExpr([](double v) { return std::abs(v) < 1e-15 ? 0.0 : v; });
  std::cout << std::fixed << shown.format(format) << "\n";
}

// "v1,v2,..." -> values; each must be a finite number.
std::vector<double> parseValues(const std::string& text) {
  std::vector<double> values;
  if (text.empty()) return values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::istringstream in(item);
    double v = 0.0;
    if (!(in >> v) || !(in >> std::ws).eof() || !std::isfinite(v))
      throw InputError(Diagnostic{
          "", 0, 0, "--q", "value " + std::to_string(values.size() + 1) + " ('" + item + "') is not a finite number"});
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

// The URDF argument: a path, or package://NAME/... found like the URDF's own meshes.
std::filesystem::path locateUrdf(const RobotOptions& options, const ModelOptions& model_options) {
  if (!options.urdf.starts_with("package://")) return options.urdf;
  std::string why;
  const std::optional<std::filesystem::path> resolved =
      PackageResolver(model_options.package_paths, model_options.use_ros_package_path)
          .resolve(options.urdf, std::filesystem::current_path(), &why);
  if (!resolved) throw InputError(Diagnostic{options.urdf, 0, 0, "", "URDF not found: " + why});
  return *resolved;
}

int runRobot(const RobotOptions& options) {
  const ModelOptions model_options = modelOptions(options);
  const KinematicModel model = KinematicModel::fromUrdfFile(locateUrdf(options, model_options), model_options);
  if (options.tip.empty()) {
    printDescription(model);
    return kExitOk;
  }
  std::optional<int> tip = model.findLink(options.tip);
  if (!tip) {
    try {
      (void)model.linkIndex(options.tip);
    } catch (const InputError& e) {  // the same message with the list of links, under --tip
      throw InputError(Diagnostic{"", 0, 0, "--tip", e.diagnostics().front().message});
    }
  }
  const std::vector<double> values = parseValues(options.q);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  if (!options.q.empty()) {
    if (static_cast<int>(values.size()) != model.nq()) {
      std::string names;
      for (const std::string& n : model.jointNames()) names += (names.empty() ? "" : ", ") + n;
      throw InputError(Diagnostic{
          "", 0, 0, "--q",
          "expected " + std::to_string(model.nq()) + " values (" + names + "), got " + std::to_string(values.size())});
    }
    for (int i = 0; i < model.nq(); ++i) q[i] = at(values, i);
  }
  const TipResult result = computeTip(model, *tip, q);
  if (options.json)
    printTipJson(options.tip, q, result);
  else
    printTipText(model, options.tip, q, result);
  return kExitOk;
}

}  // namespace

void addRobotCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("robot", "Inspect a URDF: joints, limits, collision geometry, FK");
  auto options = std::make_shared<RobotOptions>();
  cmd->add_option("urdf", options->urdf, "Robot description (URDF)")->required();
  cmd->add_option("--package-path", options->package_paths,
                  "Folder searched for package://NAME/ URIs (repeatable; searched before ROS_PACKAGE_PATH)");
  cmd->add_option("--lock", options->locks, "Lock a joint at a value, JOINT=VALUE (repeatable)");
  CLI::Option* tip = cmd->add_option("--tip", options->tip, "Print this link's world pose and Jacobian");
  cmd->add_option("--q", options->q,
                  "Joint values v1,v2,... in the order of the movable joints, root to tip (default all 0)")
      ->needs(tip);
  cmd->add_flag("--json", options->json, "With --tip: print {tip, q, position, quaternion_wxyz, jacobian} as JSON")
      ->needs(tip);
  cmd->callback([&action, options] {
    action = [options] { return runReportingInputErrors([&] { return runRobot(*options); }); };
  });
}

}  // namespace dcgplan::app

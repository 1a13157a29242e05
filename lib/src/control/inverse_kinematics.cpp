#include "dcgplan/control/inverse_kinematics.hpp"

namespace dcgplan::control {

bool solveIk(const RobotSystem& robot, kinematics::KinematicData& data, const IkTarget& target, Eigen::VectorXd& q,
             const IkOptions& options) {
  const kinematics::KinematicModel& model = *robot.model;
  const bool full = target.full_orientation;
  const bool orient = !full && target.approach.squaredNorm() > 0;
  const Eigen::Vector3d approach = orient ? Eigen::Vector3d(target.approach.normalized()) : Eigen::Vector3d::Zero();
  const Eigen::VectorXd lower = robot.spec->position_lower.array() + options.limit_margin;
  const Eigen::VectorXd upper = robot.spec->position_upper.array() - options.limit_margin;
  kinematics::Matrix6Xd J(6, robot.nq);
  const int rows = full ? 6 : orient ? 5 : 3;
  Eigen::MatrixXd task(rows, robot.nq);
  Eigen::VectorXd error(rows);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    kinematics::forwardKinematics(model, data, q, robot.spec->base_pose);
    const Pose& tool = data.linkPose(robot.tool_link);
    kinematics::pointJacobian(model, data, robot.tool_link, Eigen::Vector3d::Zero(), kinematics::PointFrame::kLink, J);
    const Eigen::Vector3d position_error = target.position - tool.translation();
    task.topRows<3>() = J.topRows<3>();
    error.head<3>() = position_error;
    double angle = 0.0;
    if (full) {
      const Eigen::AngleAxisd rotation(target.rotation * tool.linear().transpose());
      angle = rotation.angle();
      task.bottomRows<3>() = J.bottomRows<3>();
      error.tail<3>() = rotation.angle() * rotation.axis();
    } else if (orient) {
      // Only one axis matters: rotate the tool's axis (z by default) onto the direction (two
      // angular rows, the ones orthogonal to the current axis).
      const bool z_axis = target.tool_axis == Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d z = z_axis ? Eigen::Vector3d(tool.linear().col(2))
                                       : Eigen::Vector3d(tool.linear() * target.tool_axis.normalized());
      const Eigen::Vector3d rotation = z.cross(approach);
      angle = std::atan2(rotation.norm(), z.dot(approach));
      const Eigen::Vector3d axis_error =
          rotation.norm() > 1e-12 ? Eigen::Vector3d(rotation.normalized() * angle) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d x = z_axis ? Eigen::Vector3d(tool.linear().col(0)) : Eigen::Vector3d(z.unitOrthogonal());
      const Eigen::Vector3d y = z_axis ? Eigen::Vector3d(tool.linear().col(1)) : Eigen::Vector3d(z.cross(x));
      task.row(3) = x.transpose() * J.bottomRows<3>();
      task.row(4) = y.transpose() * J.bottomRows<3>();
      error[3] = x.dot(axis_error);
      error[4] = y.dot(axis_error);
    }
    if (position_error.norm() < options.position_tolerance && angle < options.angle_tolerance) return true;
    const Eigen::MatrixXd JJt = task * task.transpose() +
                                options.damping * options.damping * Eigen::MatrixXd::Identity(task.rows(), task.rows());
    Eigen::VectorXd step = task.transpose() * JJt.ldlt().solve(error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > 0.3) step *= 0.3 / largest;
    q = (q + step).cwiseMax(lower).cwiseMin(upper);
  }
  return false;
}

}  // namespace dcgplan::control

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/core/index.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "dcgplan/geometry/distance.hpp"
#include "tuning.hpp"

namespace dcgplan::control {

namespace {

constexpr double kFingertipDepth = 0.01;  // m: shapes reaching this close to the tip are fingertips

// The direction in the tool's x-y plane of the line through the fingertips: the principal axis of
// their centres (a gripper whose tool frame is turned about the approach axis, such as a flange
// frame 45 degrees from the hand's).
Eigen::Vector3d fingertipLine(const std::vector<geometry::PlacedShape>& gripper, double tip) {
  std::vector<Eigen::Vector2d> centres;
  for (const geometry::PlacedShape& s : gripper) {
    if (geometry::supportAlong(s.shape, s.offset, Eigen::Vector3d::UnitZ()) < tip - kFingertipDepth) continue;
    Eigen::Vector2d centre;
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
      centre[axis] =
          0.5 * (geometry::supportAlong(s.shape, s.offset, e) - geometry::supportAlong(s.shape, s.offset, -e));
    }
    centres.push_back(centre);
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& c : centres) mean += c / static_cast<double>(centres.size());
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& c : centres) spread += (c - mean) * (c - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> principal(spread);
  const Eigen::Vector2d line = principal.eigenvectors().col(1);  // the larger eigenvalue's
  return Eigen::Vector3d(line.x(), line.y(), 0.0).normalized();
}

}  // namespace

namespace {

// The closing fraction at which moving fingers touch `box` (at `at`, in the frame `turn` takes the
// tool frame to): the largest at which no finger shape reaches into it, by bisection; nothing when
// they reach their closed end without touching.
std::optional<double> closingToContact(const FingersAt& fingers, const Pose& turn, const geometry::ConvexShape& box,
                                       const Pose& at, geometry::DistanceSolver& solver) {
  auto gap = [&](double closing) {
    double smallest = INFINITY;
    for (const geometry::PlacedShape& s : fingers(closing))
      smallest = std::min(smallest, solver.compute(box, at, geometry::ConvexShape(s.shape), turn * s.offset).distance);
    return smallest;
  };
  if (gap(1.0) > kFingerContactTolerance) return std::nullopt;  // they close on nothing
  double touching = 0.0, inside = 1.0;
  while (inside - touching > 1e-6) {
    const double mid = 0.5 * (touching + inside);
    (gap(mid) >= 0.0 ? touching : inside) = mid;
  }
  return touching;
}

}  // namespace

GripperGrasps::GripperGrasps(const std::vector<geometry::PlacedShape>& gripper_in_tool,
                             std::shared_ptr<const ObjectShape> object, const FingersAt& fingers)
    : object_(std::move(object)) {
  const int axes = object_->axisCount();
  fits_.assign(static_cast<std::size_t>(axes * axes), GraspFit{});
  if (gripper_in_tool.empty()) return;
  double tip = -INFINITY;  // how far the gripper reaches along the approach axis (tool z)
  for (const geometry::PlacedShape& s : gripper_in_tool)
    tip = std::max(tip, geometry::supportAlong(s.shape, s.offset, Eigen::Vector3d::UnitZ()));
  // The fingertips (shapes reaching within 1 cm of the tip) lie on both sides of the tool's
  // centre line along the closing axis: an interval along x (or y) that excludes 0.
  int beside[2] = {0, 0};
  for (const geometry::PlacedShape& s : gripper_in_tool) {
    if (geometry::supportAlong(s.shape, s.offset, Eigen::Vector3d::UnitZ()) < tip - kFingertipDepth) continue;
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
      if (geometry::supportAlong(s.shape, s.offset, e) < 0.0 || geometry::supportAlong(s.shape, s.offset, -e) < 0.0)
        ++beside[axis];
    }
  }
  if (beside[1] > beside[0]) closing_direction_ = Eigen::Vector3d::UnitY();
  // Fingertips beside the centre line along both axes alike: the line through them may lie
  // between x and y. Then the fits are measured in a frame turned about z onto that line.
  std::vector<geometry::PlacedShape> gripper = gripper_in_tool;
  Pose turn = Pose::Identity();  // tool frame to the frame the fits are measured in
  if (beside[0] == beside[1]) {
    const Eigen::Vector3d line = fingertipLine(gripper_in_tool, tip);
    const double angle = std::atan2(line.y(), line.x());
    constexpr double kAxisAligned = 1e-6;  // rad: x or y as they are, bit for bit
    const double from_axis = std::remainder(angle, M_PI / 2);
    if (std::abs(from_axis) > kAxisAligned && line.allFinite()) {
      closing_direction_ = line;
      turn.linear() = Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (geometry::PlacedShape& s : gripper) s.offset = turn * s.offset;
    }
  }
  std::vector<geometry::ConvexShape> shapes;
  for (const geometry::PlacedShape& s : gripper) shapes.emplace_back(s.shape);
  const bool closes_along_y = closing_direction_.y() > 1.0 - 1e-12;
  geometry::DistanceSolver solver;
  constexpr double kStep = 0.0005;
  for (int palm = 0; palm < axes; ++palm) {
    for (int closing = 0; closing < axes; ++closing) {
      if (palm == closing) continue;
      // The object as the tool frame sees it: the closing axis along the fingers, the palm's along z.
      Eigen::Matrix3d tool_axes;
      tool_axes.col(2) = object_->axisDirection(palm);
      if (closes_along_y) {
        tool_axes.col(1) = object_->axisDirection(closing);
        tool_axes.col(0) = tool_axes.col(1).cross(tool_axes.col(2));
      } else {
        tool_axes.col(0) = object_->axisDirection(closing);
        tool_axes.col(1) = tool_axes.col(2).cross(tool_axes.col(0));
      }
      const geometry::Shape held = object_->collisionShapeIn(tool_axes);
      const double half = geometry::localBounds(held).max.z();
      const geometry::ConvexShape box(held);
      // The object's centre lies at z = d in the tool frame (tool origin = centre + d * face normal).
      const double shallowest = tip + half - std::min(kMinFingerOverlap, half);
      for (double d = tip - half + kGraspTipClearance; d <= shallowest + 1e-12; d += kStep) {
        Pose at = Pose::Identity();
        at.translation() = Eigen::Vector3d(0, 0, d);
        bool clear = true;
        for (std::size_t i = 0; i < shapes.size() && clear; ++i)
          clear = solver.compute(box, at, shapes[i], gripper[i].offset).distance >= kGraspSideClearance;
        if (!clear) continue;
        GraspFit& fit = dcgplan::at(fits_, axes * palm + closing);
        fit.fits = true;
        fit.offset = std::round(d * 1e6) / 1e6;  // micrometres: the same offset for the same geometry
        // Out far enough that the fingertips clear the face before the straight final approach.
        fit.pre_grasp = std::max(tuning::kPreGraspDistance, tip - (d - half) + tuning::kPreGraspFingerClearance);
        if (fingers) {
          const std::optional<double> contact = closingToContact(fingers, turn, box, at, solver);
          fit.fits = contact.has_value();
          fit.closing = contact.value_or(1.0);
        }
        break;
      }
    }
  }
}

AxisSet GripperGrasps::unfitClosingAxes(int face) const {
  const int palm_axis = object_->axisOfFace(face);
  AxisSet unfit;
  for (int axis = 0; axis < object_->axisCount(); ++axis)
    if (axis != palm_axis && !fit(palm_axis, axis).fits) unfit = unfit.with(axis);
  return unfit;
}

bool GripperGrasps::canGrasp(int face, AxisSet busy_axes) const {
  return !(busy_axes | unfitClosingAxes(face)).with(object_->axisOfFace(face)).holdsAll(object_->axisCount());
}

bool GripperGrasps::canGraspAny() const {
  for (const GraspFit& f : fits_)
    if (f.fits) return true;
  return false;
}

std::vector<GraspChoice> graspChoices(int face, AxisSet busy_axes, const GripperGrasps& gripper) {
  busy_axes = busy_axes | gripper.unfitClosingAxes(face);
  // Canonical grasp frame (x = closing, z = approach) to tool frame: a turn about z that takes
  // the gripper's closing direction onto x.
  const Eigen::Vector3d& closing = gripper.closingDirection();
  const Eigen::Matrix3d canonical_to_tool =
      Eigen::AngleAxisd(-std::atan2(closing.y(), closing.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ObjectShape& object = gripper.object();
  const int palm_axis = object.axisOfFace(face);
  std::vector<GraspChoice> choices;
  for (int axis = 0; axis < object.axisCount(); ++axis) {
    if (axis == palm_axis || busy_axes.contains(axis)) continue;
    for (double sign : {1.0, -1.0})
      choices.push_back(GraspChoice{object.graspFrame(face, axis, sign) * canonical_to_tool, object.faceNormal(face),
                                    axis, gripper.fit(palm_axis, axis)});
  }
  return choices;
}

std::optional<GraspChoice> chooseGrasp(int face, AxisSet busy_axes, const Eigen::Matrix3d& object_rotation,
                                       const Eigen::Matrix3d& tool_rotation, const GripperGrasps& gripper) {
  std::optional<GraspChoice> best;
  double best_angle = 1e9;
  for (const GraspChoice& choice : graspChoices(face, busy_axes, gripper)) {
    const double angle = Eigen::AngleAxisd(tool_rotation.transpose() * object_rotation * choice.tool_in_object).angle();
    if (angle < best_angle) best_angle = angle, best = choice;
  }
  return best;
}

void graspFaces(const Pose& grasp, const GripperGrasps& gripper, int& palm_face, int& closing_axis) {
  const Eigen::Matrix3d tool_in_object = grasp.linear().transpose();
  const Eigen::Vector3d approach = tool_in_object.col(2);  // = -normal of the palm face
  const Eigen::Vector3d closing = tool_in_object * gripper.closingDirection();
  const ObjectShape& object = gripper.object();
  palm_face = object.restingFace(-approach);  // the face whose normal is nearest -approach
  closing_axis = 0;
  for (int axis = 1; axis < object.axisCount(); ++axis)
    if (std::abs(closing.dot(object.axisDirection(axis))) > std::abs(closing.dot(object.axisDirection(closing_axis))))
      closing_axis = axis;
}

std::vector<int> freeFaces(const Pose& grasp, const GripperGrasps& gripper) {
  int palm_face = 0, closing_axis = 0;
  graspFaces(grasp, gripper, palm_face, closing_axis);
  return gripper.object().freeFaces(palm_face, closing_axis);
}

AxisSet heldAxes(const Pose& grasp, const GripperGrasps& gripper) {
  int palm_face = 0, closing_axis = 0;
  graspFaces(grasp, gripper, palm_face, closing_axis);
  return gripper.object().graspAxes(palm_face, closing_axis);
}

Pose toolInObject(const GraspChoice& choice) {
  Pose tool = Pose::Identity();
  tool.linear() = choice.tool_in_object;
  tool.translation() = choice.fit.offset * choice.palm_normal;
  return tool;
}

bool handReachesIntoSurface(const std::vector<geometry::PlacedShape>& hand, const ObjectShape& object,
                            const Pose& grasp, int face, const SurfaceSpec& surface,
                            const Eigen::Vector3d& object_position) {
  const Pose tool_in_box = grasp.inverse();
  const Eigen::Vector3d normal = object.faceNormal(face);
  const double half_height = object.restingHeight(face);
  double past_face = -INFINITY;  // how far the hand reaches past the face's plane
  double radius = 0.0;           // about the box's centre, holding all of the hand
  for (const geometry::PlacedShape& shape : hand) {
    const Pose pose = tool_in_box * shape.offset;
    past_face = std::max(past_face, geometry::supportAlong(shape.shape, pose, normal) - half_height);
    Eigen::Vector3d corner;  // of the shape's bounding box in the box frame, farthest from the centre
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
      corner[axis] = std::max(std::abs(geometry::supportAlong(shape.shape, pose, e)),
                              std::abs(geometry::supportAlong(shape.shape, pose, -e)));
    }
    radius = std::max(radius, corner.norm());
  }
  return past_face > -tuning::kFailDistance && surface.isOver(object_position, radius);
}

}  // namespace dcgplan::control

#include "dcgplan/modes/object_shape.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dcgplan/kinematics/dynamics.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan {

int ObjectShape::restingFace(const Eigen::Vector3d& down) const {
  int best = 0;
  for (int face = 1; face < faceCount(); ++face)
    if (faceNormal(face).dot(down) > faceNormal(best).dot(down)) best = face;
  return best;
}

Eigen::Matrix3d ObjectShape::restingRotation(int face, double yaw, const Eigen::Matrix3d& surface_rotation) const {
  // In the surface's frame: the face's normal turned onto -z, then about z to the yaw.
  const Eigen::Matrix3d down = rotationBetween(faceNormal(face), -Eigen::Vector3d::UnitZ());
  const double turn = yaw - GoalSpec::yawOn(down, Eigen::Matrix3d::Identity());
  return surface_rotation * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
}

Eigen::Matrix3d ObjectShape::graspFrame(int face, int closing_axis, double sign) const {
  Eigen::Matrix3d frame;
  frame.col(0) = sign * axisDirection(closing_axis);
  frame.col(2) = -faceNormal(face);
  frame.col(1) = frame.col(2).cross(frame.col(0));
  return frame;
}

std::vector<int> ObjectShape::freeFaces(int palm_face, int closing_axis) const {
  std::vector<int> faces;
  for (int face = 0; face < faceCount(); ++face)
    if (face != palm_face && axisOfFace(face) != closing_axis) faces.push_back(face);
  return faces;
}

double ObjectShape::largestRestingHeight() const {
  double largest = 0.0;
  for (int face = 0; face < faceCount(); ++face) largest = std::max(largest, restingHeight(face));
  return largest;
}

double ObjectShape::smallestRestingHeight() const {
  double smallest = INFINITY;
  for (int face = 0; face < faceCount(); ++face) smallest = std::min(smallest, restingHeight(face));
  return smallest;
}

std::string_view BoxShape::faceName(int face) const { return objectFaceName(face); }

Eigen::Vector3d BoxShape::faceNormal(int face) const {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  normal[axisOfFace(face)] = (face % 2 == 0) ? 1.0 : -1.0;
  return normal;
}

geometry::Shape BoxShape::collisionShapeIn(const Eigen::Matrix3d& frame) const {
  // A frame along the box's axes (each column one signed unit vector) sees a box again, with its
  // edges in the frame's order, exactly; another frame sees the hull of the turned corners.
  Eigen::Vector3d edges;
  for (int k = 0; k < 3; ++k) {
    int axis = 0;
    const double largest = frame.col(k).cwiseAbs().maxCoeff(&axis);
    if (largest != 1.0) {  // the eight corners are the hull's vertices, its edges join them
      auto corners = std::make_shared<std::vector<Eigen::Vector3d>>();
      auto edges = std::make_shared<std::vector<std::vector<int>>>();
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
        corners->push_back(frame.transpose() * corner.cwiseProduct(size_));
        edges->push_back({c ^ 1, c ^ 2, c ^ 4});  // the corners that differ in one coordinate
      }
      return geometry::ConvexHull{std::move(corners), "box", std::move(edges)};
    }
    edges[k] = size_[axis];
  }
  return geometry::Box{edges};
}

Eigen::Matrix3d BoxShape::inertia(double mass) const { return kinematics::boxInertia(mass, size_); }

std::shared_ptr<const ObjectShape> makeObjectShape(const ObjectSpec& object) {
  return std::make_shared<const BoxShape>(object.size);
}

}  // namespace dcgplan

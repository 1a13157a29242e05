#pragma once
// The manipulated object's model: everything the modes, the controllers, the target sampler, the
// verifier and the viewer need to know about its shape, behind one interface.
//
// - Faces: the flat sides it can rest on and a palm can press, numbered 0..faceCount()-1, each
//   with a name and an outward normal in the object's frame.
// - Axes: the directions the fingers can close along (0..axisCount()-1). Every face has an axis
//   (the one it is normal to), and a grasp uses two: its palm face's and the closing axis. A
//   second support needs a face and a closing axis outside them (AxisSet).
// - Size: resting heights, how far it reaches, its inertia and its collision shape.
//
// BoxShape is the one shape there is (docs/architecture.md says what another shape takes).

#include <Eigen/Core>
#include <memory>
#include <string_view>
#include <vector>

#include "dcgplan/geometry/shapes.hpp"

namespace dcgplan {

struct ObjectSpec;

// A set of the object's axes, e.g. those that supports already use (a resting face's axis, a
// gripper's palm axis and closing axis): another gripper needs a palm axis and a closing axis
// outside it.
class AxisSet {
 public:
  AxisSet() = default;
  static AxisSet of(int axis) { return AxisSet().with(axis); }
  AxisSet with(int axis) const { return AxisSet(bits_ | (1u << axis)); }
  AxisSet operator|(AxisSet other) const { return AxisSet(bits_ | other.bits_); }
  bool contains(int axis) const { return (bits_ >> axis) & 1u; }
  // Whether it holds every one of axes 0..count-1.
  bool holdsAll(int count) const { return bits_ == (1u << count) - 1u; }
  bool operator==(const AxisSet&) const = default;

 private:
  explicit AxisSet(unsigned bits) : bits_(bits) {}
  unsigned bits_ = 0;
};

class ObjectShape {
 public:
  static constexpr int kMaxAxes = 16;  // AxisSet's capacity, with room to spare

  virtual ~ObjectShape() = default;

  // "box", the name a result file and a message give the shape.
  virtual std::string_view kind() const = 0;

  // --- Faces
  virtual int faceCount() const = 0;
  bool isFace(int face) const { return face >= 0 && face < faceCount(); }
  // The face's name ("+x" for the box); throws std::out_of_range for a number that is no face.
  virtual std::string_view faceName(int face) const = 0;
  // Outward unit normal of a face in the object's frame.
  virtual Eigen::Vector3d faceNormal(int face) const = 0;
  // The face parallel to `face` on the object's other side (up when `face` rests on a surface).
  virtual int oppositeFace(int face) const = 0;
  // The height of the centre above a surface the object rests on with `face`.
  virtual double restingHeight(int face) const = 0;
  // The face whose outward normal points most nearly along `down` (in the object's frame).
  int restingFace(const Eigen::Vector3d& down) const;
  // The object's rotation when it rests with `face` on a surface of rotation `surface_rotation`
  // and has yaw `yaw` on it (GoalSpec::yawOn).
  Eigen::Matrix3d restingRotation(int face, double yaw, const Eigen::Matrix3d& surface_rotation) const;

  // --- Axes and grasps
  virtual int axisCount() const = 0;
  // The axis a face is normal to.
  virtual int axisOfFace(int face) const = 0;
  // The unit direction of an axis in the object's frame.
  virtual Eigen::Vector3d axisDirection(int axis) const = 0;
  // The grasp frame for the palm on `face` and the fingers closing along `closing_axis` in
  // direction `sign` (+1 or -1): x along the closing direction, z the approach (into the face), in
  // the object's frame.
  Eigen::Matrix3d graspFrame(int face, int closing_axis, double sign) const;
  // The axes a grasp uses: its palm's and its fingers'.
  AxisSet graspAxes(int palm_face, int closing_axis) const {
    return AxisSet::of(axisOfFace(palm_face)).with(closing_axis);
  }
  // The faces a grasp leaves free for another support: all but the palm's and the fingers' (the
  // face opposite the palm is free: the object held from above rests on its bottom face).
  std::vector<int> freeFaces(int palm_face, int closing_axis) const;

  // --- Size and body
  // The collision shape in the object's frame, centred.
  virtual geometry::Shape collisionShape() const = 0;
  // The collision shape expressed in a frame whose axes, in the object's frame, are the columns
  // of `frame` (a rotation): how a gripper whose tool frame that is sees the object.
  virtual geometry::Shape collisionShapeIn(const Eigen::Matrix3d& frame) const = 0;
  // The radius of the smallest sphere about the centre that holds the object.
  virtual double boundingRadius() const = 0;
  // The largest and the smallest resting height: how far the object reaches out over a support's
  // edge, and how low its centre can come above a surface.
  double largestRestingHeight() const;
  double smallestRestingHeight() const;
  // Inertia about the centre, in the object's frame, for a solid of `mass` kg.
  virtual Eigen::Matrix3d inertia(double mass) const = 0;
};

// A box centred in its frame with edges `size`. Faces by their outward normal: 0 +x, 1 -x, 2 +y,
// 3 -y, 4 +z, 5 -z (objectFaceName); axes x, y, z (0, 1, 2).
class BoxShape final : public ObjectShape {
 public:
  explicit BoxShape(const Eigen::Vector3d& size) : size_(size) {}
  const Eigen::Vector3d& size() const { return size_; }

  std::string_view kind() const override { return "box"; }
  int faceCount() const override { return 6; }
  std::string_view faceName(int face) const override;
  Eigen::Vector3d faceNormal(int face) const override;
  int oppositeFace(int face) const override { return face ^ 1; }
  double restingHeight(int face) const override { return size_[axisOfFace(face)] / 2.0; }
  int axisCount() const override { return 3; }
  int axisOfFace(int face) const override { return face / 2; }
  Eigen::Vector3d axisDirection(int axis) const override { return Eigen::Vector3d::Unit(axis); }
  geometry::Shape collisionShape() const override { return geometry::Box{size_}; }
  geometry::Shape collisionShapeIn(const Eigen::Matrix3d& frame) const override;
  double boundingRadius() const override { return 0.5 * size_.norm(); }
  Eigen::Matrix3d inertia(double mass) const override;

 private:
  Eigen::Vector3d size_;
};

// The shape a scenario's object has.
std::shared_ptr<const ObjectShape> makeObjectShape(const ObjectSpec& object);

}  // namespace dcgplan

#pragma once
// The manipulated object: a box, and everything that depends on its being a box — its faces, the
// face it rests on, its grasp frames and which faces and axes a grasp leaves free. The modes, the
// controllers, the target sampler and the verifier ask it instead of counting faces themselves.
//
// Faces are numbered by their outward normal in the box's frame: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z,
// 5 -z. A grasp puts the palm on one face and closes the fingers along another box axis (x, y
// or z: 0, 1, 2).

#include <Eigen/Core>
#include <string_view>
#include <vector>

namespace dcgplan {

// A set of box axes, e.g. those that supports already use (a resting face's axis, a gripper's
// palm axis and closing axis): another gripper needs a palm axis and a closing axis outside it.
class AxisSet {
 public:
  AxisSet() = default;
  static AxisSet of(int axis) { return AxisSet().with(axis); }
  AxisSet with(int axis) const { return AxisSet(bits_ | (1u << axis)); }
  AxisSet operator|(AxisSet other) const { return AxisSet(bits_ | other.bits_); }
  bool contains(int axis) const { return (bits_ >> axis) & 1u; }
  bool all() const { return bits_ == 0b111u; }
  bool operator==(const AxisSet&) const = default;

 private:
  explicit AxisSet(unsigned bits) : bits_(bits) {}
  unsigned bits_ = 0;
};

class BoxObject {
 public:
  static constexpr int kFaceCount = 6;

  BoxObject() = default;
  explicit BoxObject(const Eigen::Vector3d& size) : size_(size) {}
  const Eigen::Vector3d& size() const { return size_; }

  // "+x", "-x", "+y", "-y", "+z", "-z"; throws std::out_of_range for another number.
  static std::string_view faceName(int face);
  static bool isFace(int face) { return face >= 0 && face < kFaceCount; }
  // Outward unit normal of a face in the box's frame.
  static Eigen::Vector3d faceNormal(int face);
  // The box axis a face is normal to.
  static int axisOfFace(int face) { return face / 2; }
  static int oppositeFace(int face) { return face ^ 1; }

  // The height of the centre above a surface the box rests on with `face` (half its edge there).
  double restingHeight(int face) const { return size_[axisOfFace(face)] / 2.0; }
  // The face whose outward normal points most nearly along `down` (in the box's frame).
  static int restingFace(const Eigen::Vector3d& down);
  // The box's rotation when it rests with `face` on a surface of rotation `surface_rotation` and
  // has yaw `yaw` on it (GoalSpec::yawOn).
  static Eigen::Matrix3d restingRotation(int face, double yaw, const Eigen::Matrix3d& surface_rotation);

  // The grasp frame for the palm on `face` and the fingers closing along box axis `closing_axis`
  // in direction `sign` (+1 or -1): x along the closing direction, z the approach (into the
  // face), in the box's frame.
  static Eigen::Matrix3d graspFrame(int face, int closing_axis, double sign);
  // The axes a grasp uses: its palm's and its fingers'.
  static AxisSet graspAxes(int palm_face, int closing_axis) {
    return AxisSet::of(axisOfFace(palm_face)).with(closing_axis);
  }
  // The faces a grasp leaves free for another support: all but the palm's and the fingers'.
  static std::vector<int> freeFaces(int palm_face, int closing_axis);

 private:
  Eigen::Vector3d size_ = Eigen::Vector3d::Zero();
};

}  // namespace dcgplan

#pragma once
// Grasp frames on the object: which face the palm takes and along which of its axes the fingers close.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "dcgplan/core/index.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/modes/object_shape.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::control {

// Where a gripper holds the object with its palm on a face of one of the object's axes and the
// fingers closing along another.
struct GraspFit {
  bool fits = false;       // the box fits between the fingers with clearance
  double offset = 0.0;     // m: tool origin from the cube centre, along the palm face's outward normal
  double pre_grasp = 0.0;  // m: the pre-grasp pose lies this far farther out along that normal
  // Moving fingers: how far they close, from open (0) towards their closed end (1), until they
  // touch the box's side faces at this fit.
  double closing = 0.0;
};

// Moving fingers in the tool frame at a closing fraction from open (0) to their closed end (1):
// the shapes of the bodies the finger joints move.
using FingersAt = std::function<std::vector<geometry::PlacedShape>(double closing)>;

// How a robot's gripper can hold the object, derived from the collision geometry of the bodies
// rigidly attached to its tool link (fingers, palm, flange) and from the object's collision shape:
// for every pair (palm axis, closing axis) of the object's axes the object, placed in the tool
// frame (x = closing, z = approach), must keep a clearance from all gripper geometry, the
// fingertips must stay above the face opposite the palm (so they never touch the surface the box
// is put on), and the fingers must cover part of the side faces. Among the depths that satisfy
// this the deepest is taken (docs/planner.md, "Grasps").
class GripperGrasps {
 public:
  GripperGrasps() = default;
  // `gripper`: the shapes of the gripper's bodies with their poses in the tool frame (moving
  // fingers open). `fingers`, for moving fingers: where they are as they close; a fit then needs
  // them to touch the box before their closed end (GraspFit::closing).
  GripperGrasps(const std::vector<geometry::PlacedShape>& gripper, std::shared_ptr<const ObjectShape> object,
                const FingersAt& fingers = {});

  const ObjectShape& object() const { return *object_; }
  const GraspFit& fit(int palm_axis, int closing_axis) const {
    return at(fits_, object_->axisCount() * palm_axis + closing_axis);
  }
  // The tool-frame axis along which the fingers close: x or y, whichever separates the fingertips
  // (our arm closes along x, the Panda's hand along y).
  const Eigen::Vector3d& closingDirection() const { return closing_direction_; }
  // The closing axes along which the box does not fit with the palm on `face`.
  AxisSet unfitClosingAxes(int face) const;
  bool canGraspAny() const;
  // Whether the palm can take `face` with the fingers along an axis that fits and is not busy
  // (used by another support).
  bool canGrasp(int face, AxisSet busy_axes) const;

 private:
  std::shared_ptr<const ObjectShape> object_;
  std::vector<GraspFit> fits_;  // [palm axis * axis count + closing axis]
  Eigen::Vector3d closing_direction_ = Eigen::Vector3d::UnitX();
};

// Clearances of the grasp geometry (m).
inline constexpr double kGraspSideClearance = 0.003;       // box to fingers and palm while held
inline constexpr double kFingerContactTolerance = 0.0005;  // moving fingers closed this near the box touch it
inline constexpr double kGraspTipClearance = 0.005;        // fingertips above the face opposite the palm
inline constexpr double kMinFingerOverlap = 0.02;          // fingers along the side faces (at most half the edge)

// A grasp chosen for a palm on a face: the tool frame in the object frame, the object's axis the
// fingers close along, and where the tool sits.
struct GraspChoice {
  Eigen::Matrix3d tool_in_object = Eigen::Matrix3d::Identity();
  Eigen::Vector3d palm_normal = Eigen::Vector3d::UnitZ();  // the palm face's outward normal, object frame
  int closing_axis = 0;
  GraspFit fit;
};

// Every grasp with the palm on `face`: the fingers along each of the object's axes that is free
// (not in `busy_axes`) and that the object fits across, both ways round.
std::vector<GraspChoice> graspChoices(int face, AxisSet busy_axes, const GripperGrasps& gripper);

// The grasp for a palm on face `face`, closing along the free axis nearest to the tool's current
// orientation that the object fits across; `busy_axes`: the axes another support uses (a
// resting face, or the other gripper's palm and fingers). Nothing if no axis is free.
std::optional<GraspChoice> chooseGrasp(int face, AxisSet busy_axes, const Eigen::Matrix3d& object_rotation,
                                       const Eigen::Matrix3d& tool_rotation, const GripperGrasps& gripper);

// The tool's pose in the object frame when it holds the object by `choice` (the inverse of the
// grasp, the object's pose in the tool frame).
Pose toolInObject(const GraspChoice& choice);

// Whether a hand holding the object by `grasp` (the object's pose in the tool frame) would reach
// into `surface` with the object resting on `face` at `object_position`: some part of the hand
// (`hand`: the shapes rigid with the tool, in the tool frame) lies past that face's plane, and all
// of it is over the surface. Then the hand cannot hold the object there, whatever the arm's
// configuration.
bool handReachesIntoSurface(const std::vector<geometry::PlacedShape>& hand, const ObjectShape& object,
                            const Pose& grasp, int face, const SurfaceSpec& surface,
                            const Eigen::Vector3d& object_position);

// The palm face and the closing axis of a grasp given as the object's pose in the tool frame of
// `gripper`.
void graspFaces(const Pose& grasp, const GripperGrasps& gripper, int& palm_face, int& closing_axis);

// The faces a held object leaves free for another support: all but the palm's and the fingers'.
std::vector<int> freeFaces(const Pose& grasp, const GripperGrasps& gripper);

// The object's axes a grasp uses (the palm's axis and the closing axis), busy for another gripper.
AxisSet heldAxes(const Pose& grasp, const GripperGrasps& gripper);

}  // namespace dcgplan::control

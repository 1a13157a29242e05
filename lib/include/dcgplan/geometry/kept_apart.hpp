#pragma once
// Pairs of one robot's links that its joint limits keep apart: in every configuration within the
// limits the two bodies are at least `clearance` apart. A controller need not check them (their
// barrier could never be the one that holds), the verifier still does.
//
// The proof is a branch and bound over the joints on the tree path between the two links (the
// only ones that move them relative to each other). Turning joint j by δ moves any point of a
// body by at most δ times its distance from j's axis, so over a box of joint values
//   d(q) >= d(centre) - Σ_j L_j h_j,
// with h_j the box's half-widths and L_j a bound of that distance in any configuration (exact
// where the body is rigid with the joint's side, else the distance of the next joint's pivot
// plus the frame offsets beyond it and the body's radius). Boxes are split along the largest term
// until every box's bound reaches the clearance. A configuration closer than the clearance, a
// prismatic joint on the path, more joints than `max_coordinates` or more than `max_evaluations`
// distance queries leave the pair checked.
//
//   CollisionScene scene(world.description);
//   auto pairs = pairsKeptApartByLimits(scene, world.robots[r], model, 0.01);

#include <cstddef>
#include <vector>

#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/geometry/scene.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::geometry {

struct KeptApartOptions {
  int max_coordinates = 3;      // joint coordinates on the path between the two links
  int max_evaluations = 20000;  // distance queries per pair before giving up
};

struct KeptApartPair {
  BodyPair pair;
  std::size_t index_a = 0, index_b = 0;  // of the two bodies in RobotBodies::bodies
  double lower_bound = 0.0;              // proved: the pair's distance is at least this (>= the clearance)
  int evaluations = 0;                   // distance queries the proof took
};

// The pairs of `robot`'s bodies, not excluded yet, that the joint limits of `model` keep at least
// `clearance` apart. Continuous joints are taken over a full turn. `scene` holds the robot's
// bodies; the poses of the pairs' bodies are left as the proof last set them.
std::vector<KeptApartPair> pairsKeptApartByLimits(CollisionScene& scene, const RobotBodies& robot,
                                                  const kinematics::KinematicModel& model, double clearance,
                                                  const KeptApartOptions& options = {});

}  // namespace dcgplan::geometry

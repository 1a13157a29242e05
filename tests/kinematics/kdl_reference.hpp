#pragma once
// Reference forward kinematics and Jacobians from KDL (orocos-kdl + kdl_parser), test only.
// kdl_parser knows no mimic or locked joints: every URDF joint that moves is a KDL joint, and we
// feed it the value our model gives that joint. KDL trees cache joint poses: one per test, no
// sharing between threads.

#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "kinematics_test_support.hpp"

namespace dcgplan::kinematics::test {

struct KdlComparison {
  int configurations = 0;
  int links_compared = 0;
  double position = 0.0;  // largest |p_ours - p_kdl|
  double rotation = 0.0;  // largest |R_ours - R_kdl| entry
  double jacobian = 0.0;  // largest |J_ours - J_kdl| entry
};

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Compares the world pose and the Jacobian (at the link origin) of every link but the root, base at
// identity, at `samples` random configurations.
inline KdlComparison compareWithKdl(const std::string& urdf_xml, const KinematicModel& model, std::mt19937& rng,
                                    int samples) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(urdf_xml, tree)) throw std::runtime_error("kdl_parser failed");
  KDL::TreeFkSolverPos_recursive fk(tree);
  KDL::TreeJntToJacSolver jac_solver(tree);
  const unsigned int nj = tree.getNrOfJoints();

  // KDL joint number -> our joint index.
  std::vector<int> kdl_joint(nj, -1);
  for (const auto& [name, element] : tree.getSegments()) {
    const KDL::Segment& segment = GetTreeElementSegment(element);
    if (segment.getJoint().getType() == KDL::Joint::None) continue;
    kdl_joint.at(GetTreeElementQNr(element)) = model.jointIndex(segment.getJoint().getName());
  }

  KdlComparison result;
  KinematicData data(model);
  Matrix6Xd J(6, model.nq());
  KDL::JntArray q_kdl(nj);
  KDL::Jacobian jac_kdl(nj);
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    forwardKinematics(model, data, q);
    for (unsigned int i = 0; i < nj; ++i) {
      const Joint& joint = model.joint(kdl_joint[i]);
      q_kdl(i) = joint.locked_value ? *joint.locked_value : data.joint_value[kdl_joint[i]];
    }
    for (int l = 1; l < model.numLinks(); ++l) {
      const std::string& name = model.link(l).name;
      KDL::Frame frame;
      if (fk.JntToCart(q_kdl, frame, name) < 0) throw std::runtime_error("KDL FK failed for " + name);
      const Pose& ours = data.link_pose[static_cast<std::size_t>(l)];
      for (int r = 0; r < 3; ++r) {
        result.position = std::max(result.position, std::abs(ours.translation()[r] - frame.p(r)));
        for (int c = 0; c < 3; ++c)
          result.rotation = std::max(result.rotation, std::abs(ours.linear()(r, c) - frame.M(r, c)));
      }
      if (jac_solver.JntToJac(q_kdl, jac_kdl, name) < 0) throw std::runtime_error("KDL Jacobian failed for " + name);
      // Our column k sums multiplier * (KDL column) over the joints driven by coordinate k.
      Matrix6Xd expected = Matrix6Xd::Zero(6, model.nq());
      for (unsigned int i = 0; i < nj; ++i) {
        const Joint& joint = model.joint(kdl_joint[i]);
        if (joint.q_index < 0) continue;
        for (int r = 0; r < 6; ++r)
          expected(r, joint.q_index) += joint.multiplier * jac_kdl(static_cast<unsigned int>(r), i);
      }
      pointJacobian(model, data, l, Eigen::Vector3d::Zero(), PointFrame::kLink, J);
      result.jacobian = std::max(result.jacobian, (J - expected).cwiseAbs().maxCoeff());
      ++result.links_compared;
    }
    ++result.configurations;
  }
  return result;
}

}  // namespace dcgplan::kinematics::test

// The mass matrix and the inverse dynamics against KDL (kdl_parser on the same URDF), to 1e-9:
// ChainDynParam and ChainIdSolver_RNE on the chain from the root to the tool (side branches such as
// fingers stripped from the URDF, as a KDL chain has none), TreeIdSolver_RNE on the whole tree, and
// a held payload against KDL given the payload as one more link.
#include <tinyxml2.h>
#include <catch2/catch.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>

#include <set>

#include "dcgplan/kinematics/dynamics.hpp"
#include "kdl_reference.hpp"

using namespace dcgplan;
using namespace dcgplan::kinematics;
using namespace dcgplan::kinematics::test;

namespace {

// Our coordinates in terms of KDL's joints: KDL joint i moves as T(i, :) q (+ a locked value).
struct JointMap {
  std::vector<int> our_joint;  // per KDL joint
  Eigen::MatrixXd T;           // KDL joints x nq
};

JointMap mapJoints(const KinematicModel& model, const std::vector<std::string>& kdl_names) {
  JointMap map;
  map.T = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(kdl_names.size()), model.nq());
  for (std::size_t i = 0; i < kdl_names.size(); ++i) {
    const int j = model.jointIndex(kdl_names[i]);
    map.our_joint.push_back(j);
    const Joint& joint = model.joint(j);
    if (joint.q_index >= 0) map.T(static_cast<Eigen::Index>(i), joint.q_index) = joint.multiplier;
  }
  return map;
}

KDL::JntArray kdlArray(const Eigen::VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned int>(v.size()));
  a.data = v;
  return a;
}

// The URDF without the links that are not on the path from the root to `tip` (and their joints).
std::string stripToChain(const std::string& urdf_xml, const std::set<std::string>& keep) {
  tinyxml2::XMLDocument doc;
  REQUIRE(doc.Parse(urdf_xml.c_str()) == tinyxml2::XML_SUCCESS);
  tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  std::vector<tinyxml2::XMLElement*> drop;
  for (tinyxml2::XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "link" && !keep.count(e->Attribute("name"))) drop.push_back(e);
    if (tag == "joint" && !keep.count(e->FirstChildElement("child")->Attribute("link"))) drop.push_back(e);
  }
  for (tinyxml2::XMLElement* e : drop) robot->DeleteChild(e);
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

struct Errors {
  double mass_matrix = 0.0, bias = 0.0, tau = 0.0;
  double largest_inertia = 0.0, largest_tau = 0.0;  // that there was something to compare
  int states = 0;
};

Eigen::VectorXd randomVector(int n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// KDL joint values of a state of ours: positions of every KDL joint, rates through T.
void kdlState(const KinematicModel& model, const KinematicData& data, const JointMap& map, const Eigen::VectorXd& qd,
              const Eigen::VectorXd& qdd, KDL::JntArray& q_kdl, KDL::JntArray& qd_kdl, KDL::JntArray& qdd_kdl) {
  const auto n = static_cast<unsigned int>(map.our_joint.size());
  q_kdl.resize(n);
  for (unsigned int i = 0; i < n; ++i) {
    const Joint& joint = model.joint(map.our_joint[i]);
    q_kdl(i) = joint.locked_value ? *joint.locked_value : data.joint_value[map.our_joint[i]];
  }
  qd_kdl = kdlArray(map.T * qd);
  qdd_kdl = kdlArray(map.T * qdd);
}

// ChainDynParam and ChainIdSolver_RNE on the chain root -> tip.
Errors compareChain(const std::string& urdf_xml, const std::string& tip, const ModelOptions& options, int samples,
                    std::mt19937& rng) {
  KDL::Tree full;
  REQUIRE(kdl_parser::treeFromString(urdf_xml, full));
  KDL::Chain chain;
  REQUIRE(full.getChain(full.getRootSegment()->first, tip, chain));
  std::set<std::string> keep = {full.getRootSegment()->first};
  std::vector<std::string> kdl_names;
  for (const KDL::Segment& s : chain.segments) {
    keep.insert(s.getName());
    if (s.getJoint().getType() != KDL::Joint::None) kdl_names.push_back(s.getJoint().getName());
  }
  const KinematicModel model = KinematicModel::fromUrdfString(stripToChain(urdf_xml, keep), ".", options);
  const JointMap map = mapJoints(model, kdl_names);
  const KDL::Vector gravity(0, 0, -9.81);
  KDL::ChainDynParam dyn(chain, gravity);
  KDL::ChainIdSolver_RNE rne(chain, gravity);

  KinematicData kin(model);
  DynamicsData data(model);
  Errors e;
  for (int s = 0; s < samples; ++s, ++e.states) {
    const Eigen::VectorXd q = randomConfiguration(model, rng), qd = randomVector(model.nq(), rng, 2.0),
                          qdd = randomVector(model.nq(), rng, 10.0);
    forwardKinematics(model, kin, q, qd);
    KDL::JntArray q_kdl, qd_kdl, qdd_kdl;
    kdlState(model, kin, map, qd, qdd, q_kdl, qd_kdl, qdd_kdl);

    KDL::JntSpaceInertiaMatrix m_kdl(q_kdl.rows());
    REQUIRE(dyn.JntToMass(q_kdl, m_kdl) >= 0);
    KDL::JntArray coriolis(q_kdl.rows()), g(q_kdl.rows()), tau(q_kdl.rows());
    REQUIRE(dyn.JntToCoriolis(q_kdl, qd_kdl, coriolis) >= 0);
    REQUIRE(dyn.JntToGravity(q_kdl, g) >= 0);
    KDL::Wrenches none(chain.getNrOfSegments(), KDL::Wrench::Zero());
    REQUIRE(rne.CartToJnt(q_kdl, qd_kdl, qdd_kdl, none, tau) >= 0);

    massMatrix(model, kin, data);
    e.largest_inertia = std::max(e.largest_inertia, data.mass_matrix.cwiseAbs().maxCoeff());
    e.largest_tau = std::max(e.largest_tau, tau.data.cwiseAbs().maxCoeff());
    e.mass_matrix =
        std::max(e.mass_matrix, (data.mass_matrix - map.T.transpose() * m_kdl.data * map.T).cwiseAbs().maxCoeff());
    biasTorques(model, kin, data);
    e.bias = std::max(e.bias, (data.tau - map.T.transpose() * (coriolis.data + g.data)).cwiseAbs().maxCoeff());
    inverseDynamics(model, kin, data, qdd);
    e.tau = std::max(e.tau, (data.tau - map.T.transpose() * tau.data).cwiseAbs().maxCoeff());
  }
  return e;
}

// TreeIdSolver_RNE on the whole tree; M column by column from it (q̇ = 0, no gravity, q̈ = e_k).
// `payload`, if given, is an extra link of `urdf_xml` that our model gets as a Payload instead.
Errors compareTree(const std::string& urdf_xml, const ModelOptions& options, int samples, std::mt19937& rng,
                   const std::string& our_urdf_xml = "", const Payload& payload = {}) {
  KDL::Tree tree;
  REQUIRE(kdl_parser::treeFromString(urdf_xml, tree));
  std::vector<std::string> kdl_names(tree.getNrOfJoints());
  for (const auto& [name, element] : tree.getSegments()) {
    const KDL::Segment& segment = GetTreeElementSegment(element);
    if (segment.getJoint().getType() != KDL::Joint::None)
      kdl_names.at(GetTreeElementQNr(element)) = segment.getJoint().getName();
  }
  const KinematicModel model =
      KinematicModel::fromUrdfString(our_urdf_xml.empty() ? urdf_xml : our_urdf_xml, ".", options);
  const JointMap map = mapJoints(model, kdl_names);
  const Payload* carried = payload.link >= 0 ? &payload : nullptr;
  KDL::TreeIdSolver_RNE rne(tree, KDL::Vector(0, 0, -9.81));
  KDL::TreeIdSolver_RNE rne_no_gravity(tree, KDL::Vector::Zero());

  KinematicData kin(model);
  DynamicsData data(model);
  Errors e;
  const KDL::WrenchMap none;
  for (int s = 0; s < samples; ++s, ++e.states) {
    const Eigen::VectorXd q = randomConfiguration(model, rng), qd = randomVector(model.nq(), rng, 2.0),
                          qdd = randomVector(model.nq(), rng, 10.0);
    forwardKinematics(model, kin, q, qd);
    KDL::JntArray q_kdl, qd_kdl, qdd_kdl, tau(tree.getNrOfJoints());
    kdlState(model, kin, map, qd, qdd, q_kdl, qd_kdl, qdd_kdl);
    REQUIRE(rne.CartToJnt(q_kdl, qd_kdl, qdd_kdl, none, tau) >= 0);
    inverseDynamics(model, kin, data, qdd, kStandardGravity, carried);
    e.tau = std::max(e.tau, (data.tau - map.T.transpose() * tau.data).cwiseAbs().maxCoeff());

    Eigen::MatrixXd m_kdl(tree.getNrOfJoints(), tree.getNrOfJoints());
    KDL::JntArray zero(tree.getNrOfJoints()), unit(tree.getNrOfJoints()), column(tree.getNrOfJoints());
    for (unsigned int k = 0; k < tree.getNrOfJoints(); ++k) {
      SetToZero(unit);
      unit(k) = 1.0;
      REQUIRE(rne_no_gravity.CartToJnt(q_kdl, zero, unit, none, column) >= 0);
      m_kdl.col(k) = column.data;
    }
    massMatrix(model, kin, data, carried);
    e.mass_matrix =
        std::max(e.mass_matrix, (data.mass_matrix - map.T.transpose() * m_kdl * map.T).cwiseAbs().maxCoeff());
  }
  return e;
}

void requireAgreement(const Errors& e, int samples) {
  CHECK(e.states == samples);
  CHECK(e.largest_inertia > 0.1);
  CHECK(e.largest_tau > 1.0);
  CHECK(e.mass_matrix < 1e-9);
  CHECK(e.bias < 1e-9);
  CHECK(e.tau < 1e-9);
}

}  // namespace

TEST_CASE("our arm's mass matrix and torques agree with KDL at 100 random states", "[kinematics][kdl][dynamics]") {
  const std::string urdf = readText(armUrdf());
  REQUIRE(KinematicModel::fromUrdfString(urdf, ".").hasInertia());
  std::mt19937 rng(36);
  requireAgreement(compareChain(urdf, "tool", {}, 100, rng), 100);
  const Errors tree = compareTree(urdf, {}, 100, rng);  // the fingers included
  CHECK(tree.mass_matrix < 1e-9);
  CHECK(tree.tau < 1e-9);
}

TEST_CASE("a held payload is the same as one more link for KDL", "[kinematics][kdl][dynamics]") {
  const std::string urdf = readText(armUrdf());
  // A 0.06 m cube of 0.3 kg, turned and offset in the tool frame.
  Payload payload;
  payload.link = KinematicModel::fromUrdfString(urdf, ".").linkIndex("tool");
  const double side2 = 0.06 * 0.06, mass = 0.3;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  payload.inertial =
      Inertial{mass, Eigen::Vector3d(0.01, -0.02, 0.005),
               rotation * Eigen::Vector3d(0.8, 1.0, 1.3).asDiagonal() * (mass * side2 / 6.0) * rotation.transpose()};
  const Eigen::Matrix3d& i = payload.inertial.inertia;
  std::ostringstream link;
  link.precision(17);
  link << "<link name=\"payload\"><inertial><origin xyz=\"" << payload.inertial.com.transpose()
       << "\" rpy=\"0 0 0\"/><mass value=\"" << mass << "\"/><inertia ixx=\"" << i(0, 0) << "\" ixy=\"" << i(0, 1)
       << "\" ixz=\"" << i(0, 2) << "\" iyy=\"" << i(1, 1) << "\" iyz=\"" << i(1, 2) << "\" izz=\"" << i(2, 2)
       << "\"/></inertial></link><joint name=\"payload_mount\" type=\"fixed\"><parent link=\"tool\"/>"
          "<child link=\"payload\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint></robot>";
  std::string with_payload = urdf;
  with_payload.replace(with_payload.rfind("</robot>"), 8, link.str());

  std::mt19937 rng(37);
  const Errors e = compareTree(with_payload, {}, 100, rng, urdf, payload);
  CHECK(e.mass_matrix < 1e-9);
  CHECK(e.tau < 1e-9);
  // And the payload matters: without it the torques differ.
  std::mt19937 rng2(37);
  const Errors without = compareTree(with_payload, {}, 5, rng2, urdf);
  CHECK(without.tau > 1e-3);
}

#ifdef DCGPLAN_TEST_ROBOTS
TEST_CASE("the Panda's mass matrix and torques agree with KDL at 100 random states",
          "[kinematics][kdl][dynamics][robots]") {
  const std::string urdf = readText(pandaUrdf());
  ModelOptions options;
  options.package_paths = {DCGPLAN_ROBOTS_DIR};
  std::mt19937 rng(38);
  SECTION("fingers locked") {
    requireAgreement(compareChain(urdf, "panda_hand_tcp", options, 100, rng), 100);  // the chain has no fingers
    options.locked_joints = {{"panda_finger_joint1", 0.02}, {"panda_finger_joint2", 0.02}};
    REQUIRE(KinematicModel::fromUrdfString(urdf, ".", options).hasInertia());
    const Errors tree = compareTree(urdf, options, 100, rng);
    CHECK(tree.mass_matrix < 1e-9);
    CHECK(tree.tau < 1e-9);
  }
  SECTION("fingers free: a prismatic joint and its mimic") {
    const Errors tree = compareTree(urdf, options, 100, rng);
    CHECK(tree.states == 100);
    CHECK(tree.mass_matrix < 1e-9);
    CHECK(tree.tau < 1e-9);
  }
}
#endif

TEST_CASE("a URDF without inertials says so", "[kinematics][dynamics]") {
  const std::string urdf = readText(armUrdf());
  std::string stripped = urdf;
  for (std::size_t at; (at = stripped.find("<inertial>")) != std::string::npos;)
    stripped.erase(at, stripped.find("</inertial>", at) + 11 - at);
  CHECK_FALSE(KinematicModel::fromUrdfString(stripped, ".").hasInertia());
  // One moving body without mass is enough to lack them.
  std::string one_missing = urdf;
  const std::size_t link7 = one_missing.find("<link name=\"link_7\">");
  const std::size_t at = one_missing.find("<inertial>", link7);
  one_missing.erase(at, one_missing.find("</inertial>", at) + 11 - at);
  CHECK(KinematicModel::fromUrdfString(one_missing, ".").hasInertia());  // the gripper, fixed to link 7, has mass
  const std::size_t gripper = one_missing.find("<link name=\"gripper\">");
  for (std::size_t from = gripper; (from = one_missing.find("<inertial>", from)) != std::string::npos;)
    one_missing.erase(from, one_missing.find("</inertial>", from) + 11 - from);
  CHECK_FALSE(KinematicModel::fromUrdfString(one_missing, ".").hasInertia());
}

// `dcgplan robot`: runs the built program and checks its output and exit codes. The JSON output is
// compared with the library's own forward kinematics and Jacobian.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "kinematics_test_support.hpp"
#include "run_program.hpp"
#include "synthetic_robot.hpp"

using namespace dcgplan;
using namespace dcgplan::kinematics;
using namespace dcgplan::kinematics::test;
using Catch::Matchers::Contains;

namespace {

using Run = dcgplan::testing::ProgramRun;
using dcgplan::testing::runDcgplan;

// Checks the --json output against the library for the given model, tip and q.
void checkJson(const Run& run, const KinematicModel& model, const std::string& tip, const Eigen::VectorXd& q) {
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(run.out);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  CHECK(keys == std::vector<std::string>{"tip", "q", "position", "quaternion_wxyz", "jacobian"});
  CHECK(j["tip"] == tip);
  REQUIRE(j["q"].size() == static_cast<std::size_t>(model.nq()));
  for (int i = 0; i < model.nq(); ++i) CHECK(j["q"][static_cast<std::size_t>(i)].get<double>() == q[i]);

  KinematicData data(model);
  forwardKinematics(model, data, q);
  const int link = model.linkIndex(tip);
  const Pose& pose = data.link_pose[static_cast<std::size_t>(link)];
  REQUIRE(j["position"].size() == 3);
  for (int i = 0; i < 3; ++i)
    CHECK(j["position"][static_cast<std::size_t>(i)].get<double>() == Approx(pose.translation()[i]).margin(1e-14));
  const auto& qj = j["quaternion_wxyz"];
  REQUIRE(qj.size() == 4);
  const Eigen::Quaterniond quat(qj[0].get<double>(), qj[1].get<double>(), qj[2].get<double>(), qj[3].get<double>());
  CHECK(quat.norm() == Approx(1.0).margin(1e-12));
  CHECK(quat.w() >= 0.0);
  CHECK((quat.toRotationMatrix() - pose.linear()).cwiseAbs().maxCoeff() < 1e-12);

  Matrix6Xd J(6, model.nq());
  pointJacobian(model, data, link, Eigen::Vector3d::Zero(), PointFrame::kLink, J);
  REQUIRE(j["jacobian"].size() == 6);
  for (std::size_t r = 0; r < 6; ++r) {
    REQUIRE(j["jacobian"][r].size() == static_cast<std::size_t>(model.nq()));
    for (int c = 0; c < model.nq(); ++c)
      CHECK(j["jacobian"][r][static_cast<std::size_t>(c)].get<double>() ==
            Approx(J(static_cast<Eigen::Index>(r), c)).margin(1e-14));
  }
}

std::string joinValues(const Eigen::VectorXd& q) {
  std::ostringstream s;
  s.precision(17);
  for (Eigen::Index i = 0; i < q.size(); ++i) s << (i ? "," : "") << q[i];
  return s.str();
}

}  // namespace

TEST_CASE("dcgplan robot --json: tool pose and Jacobian of our arm", "[kinematics][cli]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  Eigen::VectorXd q(7);
  q << 0.1, -0.5, 0.3, 1.2, -0.7, 0.4, 2.5;
  checkJson(runDcgplan({"robot", armUrdf(), "--tip", "tool", "--q", joinValues(q), "--json"}), model, "tool", q);
  // Without --q the configuration is zero: the tool straight above the base.
  const Run zero = runDcgplan({"robot", armUrdf(), "--tip", "tool", "--json"});
  checkJson(zero, model, "tool", Eigen::VectorXd::Zero(7));
}

TEST_CASE("dcgplan robot says when a URDF has no inertials", "[kinematics][cli]") {
  TempDir tmp;
  std::ifstream in(armUrdf());
  std::string urdf{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (std::size_t at; (at = urdf.find("<inertial>")) != std::string::npos;)
    urdf.erase(at, urdf.find("</inertial>", at) + 11 - at);
  const std::filesystem::path file = tmp.path() / "massless.urdf";
  std::ofstream(file) << urdf;
  const Run run = runDcgplan({"robot", file.string()});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("inertials: missing for some moving link: no joint torques"));
}

TEST_CASE("dcgplan robot finds a package:// URDF on the package path", "[kinematics][cli]") {
  TempDir tmp;
  std::filesystem::create_directories(tmp.path() / "my_arm" / "urdf");
  std::filesystem::copy_file(armUrdf(), tmp.path() / "my_arm" / "urdf" / "arm.urdf");
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  Eigen::VectorXd q(7);
  q << 0.3, 0.5, -0.2, -1.1, 0.6, -0.4, 1.0;
  checkJson(runDcgplan({"robot", "package://my_arm/urdf/arm.urdf", "--package-path", tmp.path().string(), "--tip",
                        "tool", "--q", joinValues(q), "--json"}),
            model, "tool", q);
  const Run missing = runDcgplan({"robot", "package://my_arm/urdf/other.urdf", "--package-path", tmp.path().string()});
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Contains("package://my_arm/urdf/other.urdf: URDF not found"));
}

TEST_CASE("dcgplan robot prints the joint tree, limits and collision geometry", "[kinematics][cli]") {
  const Run run = runDcgplan({"robot", armUrdf()});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("robot 'iiwa14_gripper': 12 links, 11 joints, 7 coordinates in q"));
  CHECK_THAT(run.out, Contains("joint_4 (revolute, q[3], axis 0 1 0) -> link_4"));
  CHECK_THAT(run.out, Contains("tool_mount (fixed) -> tool"));
  // The moving links' masses: the iiwa 14's 17.5 kg, the palm 0.4 kg and the fingers 0.1 kg each.
  CHECK_THAT(run.out, Contains("inertials: every moving link has mass (18.1 kg moving): torque limits possible"));
  CHECK_THAT(run.out, Contains("base_link: cylinder radius 0.07 length 0.1575 at xyz (0 0 0.07875)"));
  CHECK_THAT(run.out, Contains("gripper: box size (0.11 0.04 0.02)"));
  CHECK_THAT(run.out, Contains("-2.96706"));

  const Run text = runDcgplan({"robot", armUrdf(), "--tip", "link_4", "--q", "0,0.5,0,0,0,0,0"});
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Contains("tip 'link_4'") && Contains("jacobian (6 x 7"));
}

TEST_CASE("dcgplan robot: bad input exits with code 2 and says why", "[kinematics][cli]") {
  TempDir tmp;
  const std::string bad = tmp.write("broken.urdf", "<robot name='x'><link name='a'>").string();
  Run r = runDcgplan({"robot", bad});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains(bad) && Contains("not a valid URDF"));

  r = runDcgplan({"robot", (tmp.path() / "missing.urdf").string()});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("missing.urdf") && Contains("cannot read"));

  r = runDcgplan({"robot", armUrdf(), "--tip", "nope"});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("--tip") && Contains("no link 'nope'") && Contains("link_7"));

  r = runDcgplan({"robot", armUrdf(), "--tip", "tool", "--q", "1,2,3"});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("--q: expected 7 values") && Contains("got 3"));

  r = runDcgplan({"robot", armUrdf(), "--tip", "tool", "--q", "1,x,3,4,5,6,7"});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("not a finite number"));

  r = runDcgplan({"robot", armUrdf(), "--json"});
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());

  r = runDcgplan({"robot", armUrdf(), "--lock", "joint_9=0"});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("joint_9"));
}

#ifdef DCGPLAN_TEST_ROBOTS
TEST_CASE("dcgplan robot --json on the Panda with package paths and locked fingers", "[kinematics][cli][robots]") {
  ModelOptions options;
  options.use_ros_package_path = false;
  options.package_paths = {DCGPLAN_ROBOTS_DIR};
  options.locked_joints = {{"panda_finger_joint1", 0.03}};
  const KinematicModel model = KinematicModel::fromUrdfFile(pandaUrdf(), options);
  REQUIRE(model.nq() == 7);
  Eigen::VectorXd q(7);
  q << 0.2, -0.4, 0.1, -2.0, 0.3, 1.6, 0.8;
  checkJson(runDcgplan({"robot", pandaUrdf(), "--package-path", DCGPLAN_ROBOTS_DIR, "--lock",
                        "panda_finger_joint1=0.03", "--tip", "panda_hand_tcp", "--q", joinValues(q), "--json"}),
            model, "panda_hand_tcp", q);
  // The meshes are package:// URIs: without the package path the description is refused.
  const Run r = runDcgplan({"robot", pandaUrdf()});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("package 'example-robot-data' not found"));
}
#endif

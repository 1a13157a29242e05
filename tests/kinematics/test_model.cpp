// KinematicModel: URDF loading, joint order, limits, collision geometry, locking, topology,
// package:// resolution and input errors.
#include <catch2/catch.hpp>

#include "dcgplan/core/error.hpp"
#include "kinematics_test_support.hpp"
#include "synthetic_robot.hpp"

using namespace dcgplan;
using namespace dcgplan::kinematics;
using namespace dcgplan::kinematics::test;
using Catch::Matchers::Contains;

namespace {

KinematicModel syntheticModel(const ModelOptions& options = {}) {
  return KinematicModel::fromUrdfString(syntheticUrdf(), ".", options, "synthetic.urdf");
}

// The message of the InputError thrown by f (fails the test if none is thrown).
template <class F>
std::string inputErrorOf(F&& f, std::string* file = nullptr) {
  try {
    f();
  } catch (const InputError& e) {
    if (file) *file = e.diagnostics().front().file;
    return e.what();
  }
  FAIL("no InputError thrown");
  return {};
}

}  // namespace

TEST_CASE("our arm: joints in order, limits and collision geometry as in the URDF", "[kinematics][model]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  CHECK(model.name() == "iiwa14_gripper");
  CHECK(model.urdfPath().is_absolute());
  CHECK(model.numLinks() == 12);
  CHECK(model.numJoints() == 11);
  REQUIRE(model.nq() == 7);
  CHECK(model.jointNames() ==
        std::vector<std::string>{"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7"});
  CHECK(model.link(model.rootLink()).name == "base_link");

  // Limits as written: position +-170/120/175 deg, velocity in rad/s, effort.
  CHECK(model.positionLower()[0] == Approx(-2.967060).margin(1e-12));
  CHECK(model.positionUpper()[1] == Approx(2.094395).margin(1e-12));
  CHECK(model.positionUpper()[6] == Approx(3.054326).margin(1e-12));
  CHECK(model.velocityLimit()[0] == Approx(1.483530).margin(1e-12));
  CHECK(model.velocityLimit()[4] == Approx(2.268928).margin(1e-12));
  CHECK(model.effortLimit()[0] == Approx(320));
  CHECK(model.effortLimit()[6] == Approx(40));
  const Joint& j2 = model.joint(model.jointIndex("joint_2"));
  CHECK(j2.type == JointType::kRevolute);
  CHECK(j2.axis.isApprox(Eigen::Vector3d::UnitY()));
  CHECK(j2.origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.2025)));
  const Joint& flange = model.joint(model.jointIndex("flange"));
  CHECK(flange.type == JointType::kFixed);
  CHECK(flange.q_index == -1);

  // Collision geometry per link.
  const Link& base = model.link(model.linkIndex("base_link"));
  REQUIRE(base.collisions.size() == 1);
  const auto* cylinder = std::get_if<Cylinder>(&base.collisions[0].geometry);
  REQUIRE(cylinder);
  CHECK(cylinder->radius == Approx(0.07));
  CHECK(cylinder->length == Approx(0.1575));
  CHECK(base.collisions[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.07875)));
  const Link& gripper = model.link(model.linkIndex("gripper"));
  REQUIRE(gripper.collisions.size() == 1);
  const auto* box = std::get_if<Box>(&gripper.collisions[0].geometry);
  REQUIRE(box);
  CHECK(box->size.isApprox(Eigen::Vector3d(0.11, 0.04, 0.02)));
  CHECK(geometryTypeName(gripper.collisions[0].geometry) == std::string("box"));
  CHECK(model.link(model.linkIndex("tool")).collisions.empty());
}

TEST_CASE("our arm: the tool link at q = 0 is straight above the base", "[kinematics][model]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  const Pose tool = linkPose(model, model.linkIndex("tool"), Eigen::VectorXd::Zero(7));
  // 0.36 (base to joint 2) + 0.42 + 0.40 + 0.126 (joint 6 to flange) + gripper 0.045 + 0.055.
  CHECK(tool.translation().isApprox(Eigen::Vector3d(0, 0, 1.361), 1e-12));
  CHECK(tool.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST_CASE("topology queries for an allowed-collision matrix", "[kinematics][model]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  auto L = [&](const char* name) { return model.linkIndex(name); };
  CHECK(model.rigidlyConnected(L("link_7"), L("gripper")));
  CHECK(model.rigidlyConnected(L("finger_left"), L("finger_right")));
  CHECK(model.rigidlyConnected(L("link_7"), L("tool")));
  CHECK_FALSE(model.rigidlyConnected(L("link_6"), L("link_7")));
  CHECK(model.adjacent(L("link_6"), L("link_7")));
  CHECK(model.adjacent(L("link_6"), L("finger_left")));  // across joint_7 and fixed joints
  CHECK(model.adjacent(L("finger_left"), L("link_6")));
  CHECK_FALSE(model.adjacent(L("link_5"), L("link_7")));
  CHECK_FALSE(model.adjacent(L("gripper"), L("finger_left")));  // rigid, not across a movable joint
  CHECK(model.movableJointsBetween(L("base_link"), L("tool")) == 7);
  CHECK(model.movableJointsBetween(L("link_3"), L("link_3")) == 0);
  CHECK(model.commonAncestor(L("finger_left"), L("finger_right")) == L("gripper"));
  CHECK(model.commonAncestor(L("tool"), L("link_2")) == L("link_2"));
  CHECK(model.isAncestor(L("link_2"), L("tool")));
  CHECK_FALSE(model.isAncestor(L("tool"), L("link_2")));
  CHECK(model.supportingJoints(L("tool")).size() == 7);
  CHECK(model.supportingJoints(L("base_link")).empty());
  CHECK(model.link(L("tool")).rigid_root == L("link_7"));

  // Branches: the synthetic robot's fingers hang from the hand on two mimic (movable) joints.
  const KinematicModel syn = syntheticModel();
  auto S = [&](const char* name) { return syn.linkIndex(name); };
  CHECK(syn.movableJointsBetween(S("finger_a"), S("finger_b")) == 2);
  CHECK(syn.adjacent(S("finger_a"), S("forearm")));
  CHECK(syn.rigidlyConnected(S("camera"), S("base")));
  CHECK(syn.adjacent(S("camera"), S("turntable")));
  CHECK(syn.movableJointsBetween(S("camera"), S("follower")) == 4);
}

TEST_CASE("links and joints are depth-first from the root, siblings by joint name", "[kinematics][model]") {
  const KinematicModel model = syntheticModel();
  std::vector<std::string> links, joints;
  for (const Link& l : model.links()) links.push_back(l.name);
  for (const Joint& j : model.joints()) joints.push_back(j.name);
  CHECK(links == std::vector<std::string>{"base", "turntable", "carriage", "forearm", "hand", "finger_a", "finger_b",
                                          "follower", "camera"});
  CHECK(joints == std::vector<std::string>{"a_turn", "b_lift", "c_elbow", "d_hand_mount", "e_finger_a", "f_finger_b",
                                           "g_wrist_follower", "z_camera_mount"});
  // Mimic joints have no coordinate of their own.
  CHECK(model.jointNames() == std::vector<std::string>{"a_turn", "b_lift", "c_elbow", "e_finger_a"});
  for (int l = 1; l < model.numLinks(); ++l) CHECK(model.link(l).parent_link < l);

  const Joint& turn = model.joint(model.jointIndex("a_turn"));
  CHECK(turn.type == JointType::kContinuous);
  CHECK(std::isinf(model.positionLower()[0]));
  CHECK(std::isinf(model.positionUpper()[0]));
  CHECK(std::isinf(model.velocityLimit()[0]));
  const Joint& lift = model.joint(model.jointIndex("b_lift"));
  CHECK(lift.type == JointType::kPrismatic);
  CHECK(lift.axis.isApprox(Eigen::Vector3d(1, 1, 0).normalized()));
  CHECK(lift.limits.lower == -0.2);
  CHECK(lift.limits.upper == 0.3);
  CHECK(lift.limits.velocity == 0.5);
  CHECK(lift.limits.effort == 100);
  const Joint& follower = model.joint(model.jointIndex("g_wrist_follower"));
  CHECK(follower.isMimic());
  CHECK(follower.mimic_of == model.jointIndex("c_elbow"));
  CHECK(follower.q_index == 2);
  CHECK(follower.multiplier == 0.5);
  CHECK(follower.offset == -0.1);
  const Joint& finger_b = model.joint(model.jointIndex("f_finger_b"));
  CHECK(finger_b.q_index == 3);
  CHECK(finger_b.multiplier == -2);

  const Link& turntable = model.link(model.linkIndex("turntable"));
  REQUIRE(turntable.collisions.size() == 2);
  CHECK(turntable.collisions[0].name == "ball");
  CHECK(std::get<Sphere>(turntable.collisions[0].geometry).radius == 0.05);
  CHECK(turntable.collisions[0].origin.translation().isApprox(Eigen::Vector3d(0.01, 0.02, 0.03)));
  CHECK(turntable.collisions[0].origin.linear().isApprox(rotationFromRpy(Eigen::Vector3d(0.3, 0, 0))));
  CHECK(std::get<Cylinder>(turntable.collisions[1].geometry).length == 0.3);
}

TEST_CASE("locked joints become fixed at their value", "[kinematics][model]") {
  ModelOptions options;
  options.locked_joints = {{"b_lift", 0.12}, {"e_finger_a", 0.03}};
  const KinematicModel locked = syntheticModel(options);
  const KinematicModel free = syntheticModel();
  CHECK(locked.jointNames() == std::vector<std::string>{"a_turn", "c_elbow"});
  CHECK(locked.lockedJoints().at("b_lift") == 0.12);
  const Joint& lift = locked.joint(locked.jointIndex("b_lift"));
  CHECK(lift.type == JointType::kFixed);
  CHECK(lift.urdf_type == JointType::kPrismatic);
  CHECK(lift.locked_value == 0.12);
  // The mimic of a locked joint is locked with it, at multiplier * value + offset.
  const Joint& finger_b = locked.joint(locked.jointIndex("f_finger_b"));
  CHECK(finger_b.type == JointType::kFixed);
  REQUIRE(finger_b.locked_value);
  CHECK(*finger_b.locked_value == Approx(-2 * 0.03 + 0.01));
  CHECK(locked.rigidlyConnected(locked.linkIndex("turntable"), locked.linkIndex("carriage")));

  std::mt19937 rng(7);
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd q = randomConfiguration(locked, rng);
    Eigen::VectorXd q_free(4);
    q_free << q[0], 0.12, q[1], 0.03;
    for (int l = 0; l < locked.numLinks(); ++l) {
      const int lf = free.linkIndex(locked.link(l).name);
      CHECK(linkPose(locked, l, q).isApprox(linkPose(free, lf, q_free), 1e-12));
    }
  }

  // Input errors.
  auto lockWith = [](std::map<std::string, double, std::less<>> locks) {
    ModelOptions o;
    o.locked_joints = std::move(locks);
    return [o] { (void)syntheticModel(o); };
  };
  CHECK_THAT(inputErrorOf(lockWith({{"nope", 0.0}})), Contains("no such joint"));
  CHECK_THAT(inputErrorOf(lockWith({{"d_hand_mount", 0.0}})), Contains("fixed joint"));
  CHECK_THAT(inputErrorOf(lockWith({{"b_lift", 0.5}})), Contains("outside its limits"));
}

TEST_CASE("mesh URIs: package:// through the search path, file:// and relative paths", "[kinematics][model]") {
  TempDir tmp;
  tmp.write("ws/src/my_pkg/meshes/part.stl", "solid x\nendsolid x\n");
  tmp.write("other/my_pkg/README", "");  // a second my_pkg without the mesh
  tmp.write("robot/meshes/local.stl", "solid y\nendsolid y\n");
  const std::filesystem::path expected = tmp.path() / "ws/src/my_pkg/meshes/part.stl";
  const std::string mesh =
      R"(<collision><geometry><mesh filename="package://my_pkg/meshes/part.stl" scale="1 2 3"/></geometry></collision>)";
  const std::filesystem::path urdf = tmp.write("robot/robot.urdf", syntheticUrdf(mesh));

  auto meshOf = [](const KinematicModel& m) {
    return std::get<Mesh>(m.link(m.linkIndex("camera")).collisions.at(0).geometry);
  };

  SECTION("a folder that contains the package") {
    ModelOptions options;
    options.use_ros_package_path = false;
    options.package_paths = {tmp.path() / "other", tmp.path() / "ws/src"};  // first has my_pkg but not the file
    const Mesh m = meshOf(KinematicModel::fromUrdfFile(urdf, options));
    CHECK(m.path == expected);
    CHECK(m.path.is_absolute());
    CHECK(m.uri == "package://my_pkg/meshes/part.stl");
    CHECK(m.scale.isApprox(Eigen::Vector3d(1, 2, 3)));
  }
  SECTION("the package folder itself") {
    ModelOptions options;
    options.use_ros_package_path = false;
    options.package_paths = {tmp.path() / "ws/src/my_pkg/"};
    CHECK(meshOf(KinematicModel::fromUrdfFile(urdf, options)).path == expected);
  }
  SECTION("ROS_PACKAGE_PATH, after the given package paths") {
    ScopedEnv env("ROS_PACKAGE_PATH", "/nonexistent/dcgplan:" + (tmp.path() / "ws/src").string());
    CHECK(meshOf(KinematicModel::fromUrdfFile(urdf)).path == expected);
    const PackageResolver resolver({tmp.path() / "other"});
    REQUIRE(resolver.searchPath().size() == 3);
    CHECK(resolver.searchPath()[0] == tmp.path() / "other");
    CHECK(resolver.searchPath()[2] == tmp.path() / "ws/src");
    CHECK(resolver.findPackage("my_pkg").size() == 2);
    ModelOptions no_ros;
    no_ros.use_ros_package_path = false;
    std::string file;
    const std::string message = inputErrorOf([&] { (void)KinematicModel::fromUrdfFile(urdf, no_ros); }, &file);
    CHECK(file == urdf.string());
    CHECK_THAT(message, Contains("link 'camera'") && Contains("package://my_pkg/meshes/part.stl") &&
                            Contains("package 'my_pkg' not found"));
  }
  SECTION("relative, file:// relative and file:// absolute paths") {
    for (const std::string& uri :
         {std::string("meshes/local.stl"), std::string("file://meshes/local.stl"),
          "file://" + (tmp.path() / "robot/meshes/local.stl").string(), std::string("./meshes/../meshes/local.stl")}) {
      const std::string c = "<collision><geometry><mesh filename=\"" + uri + "\"/></geometry></collision>";
      const std::filesystem::path u = tmp.write("robot/r.urdf", syntheticUrdf(c));
      const Mesh m = meshOf(KinematicModel::fromUrdfFile(u));
      CHECK(m.path == tmp.path() / "robot/meshes/local.stl");
      CHECK(m.scale.isApprox(Eigen::Vector3d::Ones()));
    }
  }
  SECTION("an unresolvable mesh names the link and the URI") {
    ModelOptions options;
    options.use_ros_package_path = false;
    options.package_paths = {tmp.path() / "other"};
    CHECK_THAT(inputErrorOf([&] { (void)KinematicModel::fromUrdfFile(urdf, options); }),
               Contains("link 'camera'") && Contains("package://my_pkg/meshes/part.stl") && Contains("has no file"));
    const std::string c = R"(<collision><geometry><mesh filename="meshes/missing.stl"/></geometry></collision>)";
    const std::filesystem::path u = tmp.write("robot/r.urdf", syntheticUrdf(c));
    CHECK_THAT(inputErrorOf([&] { (void)KinematicModel::fromUrdfFile(u); }),
               Contains("link 'camera'") && Contains("meshes/missing.stl") && Contains("no such file"));
    const std::string h = R"(<collision><geometry><mesh filename="http://example.com/a.stl"/></geometry></collision>)";
    const std::filesystem::path uh = tmp.write("robot/r.urdf", syntheticUrdf(h));
    CHECK_THAT(inputErrorOf([&] { (void)KinematicModel::fromUrdfFile(uh); }), Contains("unsupported URI scheme"));
  }
}

TEST_CASE("a bad URDF is an InputError naming the file", "[kinematics][model]") {
  TempDir tmp;
  auto errorFor = [&](const std::string& text, std::string* file) {
    const std::filesystem::path p = tmp.write("bad.urdf", text);
    const std::string message = inputErrorOf([&] { (void)KinematicModel::fromUrdfFile(p); }, file);
    CHECK(*file == p.string());
    return message;
  };
  std::string file;
  CHECK_THAT(errorFor("<robot name='x'><link name='a'>", &file), Contains("not a valid URDF"));
  CHECK_THAT(errorFor("<nothing/>", &file), Contains("not a valid URDF"));
  // Not UTF-8 (a lead byte at the very end announces bytes that are not there; TinyXML would read
  // past the text): refused at its line and column before the XML parser sees it.
  CHECK_THAT(errorFor("<robot name='x'>\n  <link name='a'/> <!-- \xE8", &file),
             Contains(":2:25: not UTF-8 text (byte 0xE8): URDF files are read as UTF-8"));
  CHECK(KinematicModel::fromUrdfString("<robot name='x'><link name='a\xC3\xA9'/></robot>", ".").numLinks() == 1);
  CHECK_THAT(errorFor(R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)",
                      &file),
             Contains("not a valid URDF"));  // revolute without <limit>
  CHECK_THAT(errorFor(R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>)",
                      &file),
             Contains("floating joints are not supported"));
  CHECK_THAT(errorFor(R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
      <limit lower="0" upper="1" velocity="1" effort="1"/></joint></robot>)",
                      &file),
             Contains("zero or invalid axis"));
  CHECK_THAT(errorFor(R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="1" velocity="1" effort="1"/><mimic joint="ghost"/></joint></robot>)",
                      &file),
             Contains("mimics unknown joint 'ghost'"));

  const std::string missing = (tmp.path() / "does_not_exist.urdf").string();
  CHECK_THAT(inputErrorOf([&] { (void)KinematicModel::fromUrdfFile(missing); }, &file), Contains("cannot read"));
  CHECK(file == missing);
}

TEST_CASE("a problem in a URDF is reported at its line and column", "[kinematics][model]") {
  TempDir tmp;
  // The diagnostic of the InputError for a URDF text (fails the test if none is thrown).
  auto diagnosticFor = [&](const std::string& text) {
    const std::filesystem::path p = tmp.write("bad.urdf", text);
    try {
      (void)KinematicModel::fromUrdfFile(p);
    } catch (const InputError& e) {
      CHECK(e.diagnostics().front().file == p.string());
      return e.diagnostics().front();
    }
    FAIL("no InputError thrown");
    return Diagnostic{};
  };
  auto at = [](const Diagnostic& d) { return std::to_string(d.line) + ":" + std::to_string(d.column); };
  const std::string head = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n";
  auto joint = [&](const std::string& type, const std::string& child, const std::string& body) {
    return head + "  <joint name=\"j\" type=\"" + type + "\">\n    <parent link=\"a\"/>\n    <child link=\"" + child +
           "\"/>\n" + body + "  </joint>\n</robot>\n";
  };
  const std::string axis = "    <axis xyz=\"0 0 1\"/>\n",
                    limit = "    <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n";
  SECTION("an XML syntax error: where the parser stopped") {
    const Diagnostic d = diagnosticFor(head + "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n");
    CHECK_THAT(d.message, Contains("not a valid URDF"));
    CHECK(d.line == 7);  // the file ends inside <robot> and <joint>
    CHECK(d.format().rfind(d.file + ":7:", 0) == 0);
  }
  SECTION("urdfdom's messages: the joint, narrowed to the element at fault") {
    CHECK(at(diagnosticFor(joint("revolute", "ghost", axis + limit))) == "7:5");  // <child link="ghost">
    CHECK(at(diagnosticFor(joint("revolute", "b", axis))) == "5:3");              // no <limit>: the joint
    CHECK(at(diagnosticFor(joint("revolute", "b", axis + "    <limit lower=\"-1\" upper=\"1\" effort=\"1\"/>\n"))) ==
          "9:5");  // <limit> without a velocity
    CHECK(at(diagnosticFor(joint("revolute", "b", "    <axis xyz=\"0 0 x\"/>\n" + limit))) == "8:5");
    CHECK(at(diagnosticFor(joint("revolut", "b", axis + limit))) == "5:3");  // unknown type
  }
  SECTION("our own messages: the joint or link they name") {
    CHECK(at(diagnosticFor(joint("floating", "b", ""))) == "5:3");
    CHECK(at(diagnosticFor(joint("prismatic", "b", "    <axis xyz=\"0 0 0\"/>\n" + limit))) == "8:5");
    const std::string mesh =
        head +
        "  <link name=\"c\">\n    <collision>\n      <geometry>\n"
        "        <mesh filename=\"meshes/missing.stl\"/>\n      </geometry>\n    </collision>\n"
        "  </link>\n  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n"
        "  <joint name=\"k\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint>\n</robot>\n";
    const Diagnostic d = diagnosticFor(mesh);
    CHECK_THAT(d.message, Contains("meshes/missing.stl"));
    CHECK(at(d) == "8:9");  // the <mesh> element
  }
  SECTION("a joint locked by the caller is not the URDF's fault: no position") {
    ModelOptions options;
    options.locked_joints = {{"nope", 0.0}};
    const std::filesystem::path p = tmp.write("good.urdf", joint("revolute", "b", axis + limit));
    try {
      (void)KinematicModel::fromUrdfFile(p, options);
      FAIL("no InputError thrown");
    } catch (const InputError& e) {
      CHECK(e.diagnostics().front().line == 0);
    }
  }
}

TEST_CASE("unknown link and joint names are input errors listing the names", "[kinematics][model]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  CHECK_FALSE(model.findLink("nope"));
  CHECK(model.findLink("tool") == model.numLinks() - 1);
  CHECK_THAT(inputErrorOf([&] { (void)model.linkIndex("nope"); }), Contains("no link 'nope'") && Contains("link_1"));
  CHECK_THAT(inputErrorOf([&] { (void)model.jointIndex("nope"); }), Contains("no joint 'nope'") && Contains("joint_1"));
}

// The controllers' barriers and the verifier check the same body pairs: both come from
// geometry::addRobot (rigid and adjacent links) and geometry::excludeTouchingPairs (touching at
// the start). Checked on our arm and, when the third-party robots are there, on two Pandas, whose
// link5 and hand are neither adjacent nor touching at the start and must stay checked.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <set>
#include <tuple>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"

using namespace dcgplan;

namespace {

using PairSet = std::set<std::tuple<std::string, std::string, std::string>>;

void add(PairSet& set, std::string a, std::string b, std::string reason) {
  if (b < a) std::swap(a, b);
  set.emplace(std::move(a), std::move(b), std::move(reason));
}

PairSet plannerExclusions(const control::System& system) {
  PairSet out;
  const geometry::SceneDescription& scene = *system.sceneDescription();
  for (const geometry::BodyPair& p : scene.acm().excludedPairs()) {
    const geometry::Exclusion reason = scene.acm().reason(p.a, p.b);
    const char* why = reason == geometry::Exclusion::kRigid      ? "rigid"
                      : reason == geometry::Exclusion::kAdjacent ? "adjacent"
                      : reason == geometry::Exclusion::kTouching ? "touching at start"
                                                                 : nullptr;
    if (why) add(out, scene.body(p.a).name, scene.body(p.b).name, why);
  }
  return out;
}

PairSet verifierExclusions(const Scenario& scenario, const control::System& system) {
  ResultFile file = makeResultSkeleton(scenario, system.graph());
  const control::State start = control::startState(system);
  const int J = system.numJoints();
  TrajectoryData& t = file.trajectory;
  t.t = Eigen::VectorXd::Zero(1);
  t.q = start.q.transpose();
  t.qd = Eigen::MatrixXd::Zero(1, J);
  t.u = Eigen::MatrixXd::Zero(1, J);
  t.object_pose = toPoseVector(start.object_pose).transpose();
  t.object_twist = Eigen::MatrixXd::Zero(1, 6);
  t.mode = {start.mode};
  const verify::Report report = verify::verifyResult(file);
  PairSet out;
  for (const verify::ExcludedPair& p : report.excluded_pairs) add(out, p.a, p.b, p.reason);
  return out;
}

void checkSamePairs(const std::filesystem::path& scenario_file) {
  const Scenario scenario = loadScenario(scenario_file);
  const control::System system(scenario);
  const PairSet planner = plannerExclusions(system);
  const PairSet verifier = verifierExclusions(scenario, system);
  CHECK(planner == verifier);
  CHECK(planner.count({"A/base_link", "surface/table", "touching at start"}) +
            planner.count({"A/panda_link0", "surface/table", "touching at start"}) ==
        1);
}

}  // namespace

TEST_CASE("barriers and verifier exclude the same pairs for our arm") {
  const auto source = std::filesystem::path(DCGPLAN_SOURCE_DIR);
  checkSamePairs(source / "scenarios" / "benchmark3.yaml");
  checkSamePairs(source / "tests" / "data" / "generality" / "different_heights.yaml");  // a base on a pedestal
}

#ifdef DCGPLAN_TEST_ROBOTS
TEST_CASE("barriers and verifier exclude the same pairs for two Pandas, link5 and the hand stay checked") {
  setenv("ROS_PACKAGE_PATH", DCGPLAN_ROBOTS_DIR, 1);
  const auto file = std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "generality" / "two_pandas.yaml";
  checkSamePairs(file);
  const Scenario scenario = loadScenario(file);
  const control::System system(scenario);
  const geometry::SceneDescription& scene = *system.sceneDescription();
  const geometry::BodyId link5 = *scene.findBody("B/panda_link5"), hand = *scene.findBody("B/panda_hand");
  CHECK_FALSE(scene.acm().excluded(link5, hand));
}
#endif

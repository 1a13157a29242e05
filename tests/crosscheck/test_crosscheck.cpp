// The independent verifier (dcgplan::crosscheck) against the planner's own (dcgplan::verify) on
// planned results: both accept them, check the same body pairs and agree on the closest approach
// and the torques; copies tampered with HDF5 (a collision, a teleporting cube, a joint over its
// limit, a switch that is not an edge, a missed goal, weak motors) are rejected by both with the
// same check, time and subject.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <tuple>

#include "dcgplan/crosscheck/crosscheck.hpp"
#include "dcgplan/verify/verify.hpp"
#include "planned_results.hpp"

using namespace dcgplan;
using Catch::Matchers::Contains;

namespace {

struct BothReports {
  ResultFile file;
  verify::Report fast;
  crosscheck::Report independent;
};

BothReports checkBoth(const std::filesystem::path& path) {
  BothReports both{readResultFile(path), {}, {}};
  both.fast = verify::verifyResult(both.file);
  both.independent = crosscheck::crosscheckResult(both.file);
  return both;
}

std::string pairKey(std::string a, std::string b) { return a < b ? a + " | " + b : b + " | " + a; }

// "a | b" with the names in order, so that pairs compare whatever order a report lists them in.
std::string orderedPair(const std::string& subject) {
  const std::size_t bar = subject.find(" | ");
  if (bar == std::string::npos) return subject;
  return pairKey(subject.substr(0, bar), subject.substr(bar + 3));
}

template <class Report>
std::set<std::string> excluded(const Report& report) {
  std::set<std::string> pairs;
  for (const auto& p : report.excluded_pairs) pairs.insert(pairKey(p.a, p.b) + ": " + p.reason);
  return pairs;
}

// The runs of one check as (subject, first sample, last sample).
template <class Report, class Kind>
std::set<std::tuple<std::string, long, long>> runs(const Report& report, Kind kind) {
  std::set<std::tuple<std::string, long, long>> out;
  for (const auto& v : report.violations)
    if (v.kind == kind) out.emplace(orderedPair(v.subject), v.first_sample, v.last_sample);
  return out;
}

// Both verifiers count the same violating samples of every check.
void sameCounts(const BothReports& both) {
  for (int k = 0; k < crosscheck::kNumViolationKinds; ++k) {
    INFO(crosscheck::kindName(static_cast<crosscheck::ViolationKind>(k))
         << "\n"
         << verify::formatReport(both.fast) << crosscheck::formatReport(both.independent));
    CHECK(both.independent.counts[k] == both.fast.counts[k]);
  }
  CHECK(std::string(crosscheck::kindName(crosscheck::ViolationKind::kGraspGeometry)) ==
        verify::kindName(verify::ViolationKind::kGraspGeometry));
}

void agreeOnAPlannedResult(const std::filesystem::path& path) {
  const BothReports both = checkBoth(path);
  INFO(verify::formatReport(both.fast) << crosscheck::formatReport(both.independent));
  CHECK(both.fast.ok());
  CHECK(both.independent.ok());
  CHECK(both.independent.samples == both.fast.samples);
  CHECK(both.independent.bodies == both.fast.bodies);
  // The pair rule: the same pairs never checked, for the same reasons, and so the same pairs checked.
  CHECK(excluded(both.independent) == excluded(both.fast));
  CHECK(both.independent.checked_pairs == both.fast.checked_pairs);
  // The closest approach: the same pair, distances within 0.1 mm (GJK/EPA in FCL and in Bullet).
  REQUIRE((both.independent.min_distance < 1e299) == (both.fast.min_distance < 1e299));
  if (both.fast.min_distance < 1e299) {
    CHECK(std::abs(both.independent.min_distance - both.fast.min_distance) <= 1e-4);
    CHECK(orderedPair(both.independent.min_distance_pair) == orderedPair(both.fast.min_distance_pair));
  }
  // The largest torques: KDL's Newton-Euler against the planner's dynamics.
  REQUIRE(both.independent.torques.size() == both.fast.torques.size());
  for (std::size_t r = 0; r < both.fast.torques.size(); ++r) {
    const verify::RobotTorques& fast = both.fast.torques[r];
    const crosscheck::RobotTorques& independent = both.independent.torques[r];
    CHECK(independent.computed == fast.computed);
    REQUIRE(independent.joints.size() == fast.joints.size());
    for (std::size_t j = 0; j < fast.joints.size(); ++j) {
      INFO(fast.joints[j].joint);
      CHECK(independent.joints[j].joint == fast.joints[j].joint);
      CHECK(std::abs(independent.joints[j].torque - fast.joints[j].torque) <=
            1e-6 * std::max(1.0, std::abs(fast.joints[j].torque)));
    }
  }
}

// Adds a smooth bump of `amplitude` (rad) to joint `column` over [t0, t0 + duration]: q, qd and u
// stay consistent with each other, so the joint checks see a smooth motion.
void bumpJoint(H5::H5File& file, const TrajectoryData& stored, const std::string& column, double amplitude, double t0,
               double duration) {
  const auto& names = stored.joint_names;
  const auto c = static_cast<hsize_t>(std::find(names.begin(), names.end(), column) - names.begin());
  REQUIRE(c < names.size());
  testing::DoubleDataset q = testing::readDoubles(file, "/trajectory/q");
  testing::DoubleDataset qd = testing::readDoubles(file, "/trajectory/qd");
  testing::DoubleDataset u = testing::readDoubles(file, "/trajectory/u");
  const double w = 2.0 * M_PI / duration;
  for (hsize_t k = 0; k < q.dims[0]; ++k) {
    const double t = stored.t[static_cast<Eigen::Index>(k)];
    if (t < t0 || t > t0 + duration) continue;
    const double s = t - t0;
    q.at(k, c) += 0.5 * amplitude * (1.0 - std::cos(w * s));
    qd.at(k, c) += 0.5 * amplitude * w * std::sin(w * s);
    u.at(k, c) += 0.5 * amplitude * w * w * std::cos(w * s);
  }
  testing::writeDoubles(file, "/trajectory/q", q);
  testing::writeDoubles(file, "/trajectory/qd", qd);
  testing::writeDoubles(file, "/trajectory/u", u);
}

// Both reject the file with runs of `kind` on the same subjects over the same samples.
template <class Kind>
void bothReject(const BothReports& both, crosscheck::ViolationKind kind, Kind fast_kind) {
  INFO(verify::formatReport(both.fast) << crosscheck::formatReport(both.independent));
  CHECK_FALSE(both.fast.ok());
  CHECK_FALSE(both.independent.ok());
  CHECK(both.independent.count(kind) > 0);
  CHECK(runs(both.independent, kind) == runs(both.fast, fast_kind));
  sameCounts(both);
}

const crosscheck::Violation& firstOf(const crosscheck::Report& report, crosscheck::ViolationKind kind) {
  for (const crosscheck::Violation& v : report.violations)
    if (v.kind == kind) return v;
  FAIL("no violation of " << crosscheck::kindName(kind));
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("benchmark 1 as planned: both verifiers accept it, check the same pairs and agree on distances and torques",
          "[crosscheck]") {
  agreeOnAPlannedResult(testing::plannedResult("scenarios/benchmark1.yaml"));
}

#ifdef DCGPLAN_TEST_ROBOTS
TEST_CASE("two Pandas as planned: both verifiers accept them, check the same pairs and agree on distances and torques",
          "[crosscheck][robots]") {
  agreeOnAPlannedResult(testing::plannedResult("tests/data/generality/two_pandas.yaml"));
}

TEST_CASE(
    "a Panda driven into the table: both report the same collisions and penetrations, and its meshes overlap the table "
    "too",
    "[crosscheck][robots]") {
  const std::filesystem::path good = testing::plannedResult("tests/data/generality/two_pandas.yaml");
  const ResultFile original = readResultFile(good);
  // The bump goes where B waits at its start (the first second or so, until A brings the cube;
  // builds with other rounding plan otherwise after that): from the start pose, 1.4 rad more on
  // the shoulder puts the hand into the table, whatever the plan does later.
  const TrajectoryData& tr = original.trajectory;
  Eigen::Index waits = 0;
  while (waits + 1 < static_cast<Eigen::Index>(tr.size()) &&
         tr.qd.row(waits + 1).segment(7, 7).cwiseAbs().maxCoeff() < 1e-9)
    ++waits;
  const double rest = tr.t[waits] - tr.t[0];
  REQUIRE(rest > 0.8);
  const auto path = testing::tamperedCopy(
      good, "panda_into_table", [&](H5::H5File& f) { bumpJoint(f, tr, "B/panda_joint2", 1.4, 0.05, rest - 0.1); });
  const BothReports both = checkBoth(path);
  bothReject(both, crosscheck::ViolationKind::kCollision, verify::ViolationKind::kCollision);
  INFO(crosscheck::formatReport(both.independent));
  // Every run's worst penetration, both with the meshes as hulls: within 0.1 mm.
  for (const verify::Violation& fast : both.fast.violations) {
    if (fast.kind != verify::ViolationKind::kCollision) continue;
    for (const crosscheck::Violation& independent : both.independent.violations)
      if (independent.kind == crosscheck::ViolationKind::kCollision &&
          orderedPair(independent.subject) == orderedPair(fast.subject) &&
          independent.first_sample == fast.first_sample)
        CHECK(std::abs(independent.worst_excess - fast.worst_excess) <= 1e-4);
  }
  CHECK(std::abs(both.independent.min_distance - both.fast.min_distance) <= 1e-4);
  CHECK_THAT(both.independent.min_distance_pair, Contains("B/panda_") && Contains("surface/table"));
  // The closest pair has a mesh, and the mesh itself overlaps the table too. How deep FCL says two
  // overlapping meshes are is no depth (it differed between a GCC and a clang build: -0.037 and
  // -0.172 m against the hulls' -0.047 and -0.040), so only the overlap is asserted.
  REQUIRE_FALSE(std::isnan(both.independent.min_distance_mesh));
  CHECK(both.independent.min_distance < -1e-3);
  CHECK(both.independent.min_distance_mesh < 0.0);
}
#endif

TEST_CASE(
    "tampered copies of a planned benchmark 1: both verifiers reject each with the check, the time and the subject",
    "[crosscheck]") {
  const std::filesystem::path good = testing::plannedResult("scenarios/benchmark1.yaml");
  const ResultFile original = readResultFile(good);
  const TrajectoryData& tr = original.trajectory;
  const long last = static_cast<long>(tr.size()) - 1;
  using K = crosscheck::ViolationKind;

  SECTION("collision: robot B's shoulder bent until its gripper hits the table") {
    const auto path =
        testing::tamperedCopy(good, "collision", [&](H5::H5File& f) { bumpJoint(f, tr, "B/joint_2", 0.8, 0.2, 1.5); });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kCollision, verify::ViolationKind::kCollision);
    const crosscheck::Violation& hit = firstOf(both.independent, K::kCollision);
    CHECK_THAT(hit.subject, Contains("B/") && Contains("surface/table"));
    CHECK(hit.t_first > 0.2);
    CHECK(hit.t_last < 1.7);
    CHECK_THAT(hit.message, Contains("surface/table") && Contains("penetrate by"));
    CHECK_THAT(crosscheck::formatReport(both.independent), Contains("collision: ") && Contains("worst at t="));
  }

  SECTION("teleport: the cube jumps 5 cm for one sample while it rests on the table") {
    const long k = 60;
    REQUIRE(original.modes.support[static_cast<std::size_t>(tr.mode[k])] == "table");
    const auto path = testing::tamperedCopy(good, "teleport", [&](H5::H5File& f) {
      testing::DoubleDataset pose = testing::readDoubles(f, "/trajectory/object_pose");
      pose.at(static_cast<hsize_t>(k), 0) += 0.05;
      testing::writeDoubles(f, "/trajectory/object_pose", pose);
    });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kObjectContinuity, verify::ViolationKind::kObjectContinuity);
    const crosscheck::Violation& jump = firstOf(both.independent, K::kObjectContinuity);
    CHECK(jump.subject == "object position");
    CHECK(jump.first_sample == k);
    CHECK(jump.t_first == tr.t[k]);
    CHECK_THAT(jump.message, Contains("teleport") && Contains("0.05"));
  }

  SECTION("a joint over its limit: the stored upper limit of A/joint_2 below the plan's largest value") {
    const Eigen::Index c = 1;  // A/joint_2
    const double highest = tr.q.col(c).maxCoeff();
    const auto path = testing::tamperedCopy(good, "position_limit", [&](H5::H5File& f) {
      std::vector<double> upper = testing::readDoublesAttribute(f, "/world/robots/A", "position_upper");
      upper[static_cast<std::size_t>(c)] = highest - 0.05;
      testing::writeDoublesAttribute(f, "/world/robots/A", "position_upper", upper);
    });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kPositionLimit, verify::ViolationKind::kPositionLimit);
    const crosscheck::Violation& over = firstOf(both.independent, K::kPositionLimit);
    long first = 0;
    while (!(tr.q(first, c) > highest - 0.05 + 1e-6)) ++first;
    CHECK(over.subject == "A/joint_2");
    CHECK(over.first_sample == first);
    CHECK_THAT(over.message, Contains("A/joint_2") && Contains("outside"));
  }

  SECTION("a mode switch that is not an edge: the plan's first switch taken out of /modes/adjacency") {
    long k = 1;
    while (tr.mode[static_cast<std::size_t>(k)] == tr.mode[static_cast<std::size_t>(k - 1)]) ++k;
    const auto from = static_cast<hsize_t>(tr.mode[static_cast<std::size_t>(k - 1)]);
    const auto to = static_cast<hsize_t>(tr.mode[static_cast<std::size_t>(k)]);
    const auto path = testing::tamperedCopy(good, "mode_switch", [&](H5::H5File& f) {
      H5::DataSet set = f.openDataSet("/modes/adjacency");
      const hsize_t m = original.modes.name.size();
      std::vector<std::uint8_t> adjacency(m * m);
      set.read(adjacency.data(), H5::PredType::NATIVE_UINT8);
      adjacency[from * m + to] = adjacency[to * m + from] = 0;
      set.write(adjacency.data(), H5::PredType::NATIVE_UINT8);
    });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kMode, verify::ViolationKind::kMode);
    const crosscheck::Violation& change = firstOf(both.independent, K::kMode);
    CHECK(change.subject == "mode switch");
    CHECK(change.first_sample == k);
    CHECK_THAT(change.message,
               Contains(original.modes.name[from] + " -> " + original.modes.name[to]) && Contains("not an edge"));
  }

  SECTION("a missed goal: the goal box moved 0.3 m away from where the cube ends") {
    const auto path = testing::tamperedCopy(good, "goal", [](H5::H5File& f) {
      for (const char* bound : {"position_min", "position_max"}) {
        std::vector<double> corner = testing::readDoublesAttribute(f, "/world/goal", bound);
        corner[1] += 0.3;
        testing::writeDoublesAttribute(f, "/world/goal", bound, corner);
      }
    });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kGoal, verify::ViolationKind::kGoal);
    const crosscheck::Violation& missed = firstOf(both.independent, K::kGoal);
    CHECK(missed.subject == "goal region");
    CHECK(missed.first_sample == last);
    CHECK_THAT(missed.message, Contains("outside the goal box") && Contains("mm"));
  }

  SECTION("weak motors: robot B's effort limits a tenth of the stored ones") {
    const auto path = testing::tamperedCopy(good, "torques", [](H5::H5File& f) {
      std::vector<double> effort = testing::readDoublesAttribute(f, "/world/robots/B", "effort_limit");
      for (double& e : effort) e *= 0.1;
      testing::writeDoublesAttribute(f, "/world/robots/B", "effort_limit", effort);
    });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kTorqueLimit, verify::ViolationKind::kTorqueLimit);
    CHECK_THAT(firstOf(both.independent, K::kTorqueLimit).subject, Catch::Matchers::StartsWith("B/joint_"));
    CHECK_THAT(firstOf(both.independent, K::kTorqueLimit).message, Contains("exceeds its effort limit"));
  }
}

TEST_CASE("a goal with a yaw range as planned passes both verifiers, a range or an up face the cube misses fails both",
          "[crosscheck]") {
  const std::filesystem::path good = testing::plannedResult("tests/data/generality/goal_yaw_range.yaml");
  const ResultFile original = readResultFile(good);
  REQUIRE(original.world.goal_yaw_range);
  const TrajectoryData& tr = original.trajectory;
  const long last = static_cast<long>(tr.size()) - 1;
  const Eigen::Matrix<double, 7, 1> final_pose = tr.object_pose.row(last).transpose();
  const double yaw =
      GoalSpec::yawOn(fromPoseVector(final_pose).linear(), Eigen::Matrix3d::Identity());  // the table is not turned
  {
    const BothReports both = checkBoth(good);
    INFO(verify::formatReport(both.fast) << crosscheck::formatReport(both.independent));
    CHECK(both.fast.ok());
    CHECK(both.independent.ok());
    CHECK(yaw >= original.world.goal_yaw_range->x());
    CHECK(yaw <= original.world.goal_yaw_range->y());
  }
  using K = crosscheck::ViolationKind;
  SECTION("the range turned half a turn away from the final yaw") {
    const auto path = testing::tamperedCopy(good, "yaw", [&](H5::H5File& f) {
      testing::writeDoublesAttribute(f, "/world/goal", "yaw_range", {yaw + M_PI - 0.2, yaw + M_PI + 0.2});
    });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kGoal, verify::ViolationKind::kGoal);
    const crosscheck::Violation& missed = firstOf(both.independent, K::kGoal);
    CHECK(missed.subject == "goal yaw");
    CHECK(missed.first_sample == last);
    CHECK(missed.worst_excess == Approx(M_PI - 0.2).margin(1e-6));
    CHECK_THAT(missed.message, Contains("outside the goal's range"));
  }
  SECTION("the same range a full turn later: the yaw is taken modulo a turn") {
    const Eigen::Vector2d range = *original.world.goal_yaw_range;
    const auto path = testing::tamperedCopy(good, "yaw_turn", [&](H5::H5File& f) {
      testing::writeDoublesAttribute(f, "/world/goal", "yaw_range", {range.x() + 2 * M_PI, range.y() + 2 * M_PI});
    });
    const BothReports both = checkBoth(path);
    CHECK(both.fast.ok());
    CHECK(both.independent.ok());
  }
  SECTION("the goal wants the cube the other way up than it ends") {
    // The face up at the end: the cube axis nearest the vertical, with its sign.
    const Eigen::Vector3d up = fromPoseVector(final_pose).linear().row(2).transpose();
    Eigen::Index axis = 0;
    up.cwiseAbs().maxCoeff(&axis);
    const std::string ends_up = std::string(up[axis] > 0 ? "+" : "-") + "xyz"[axis];
    const std::string wanted = std::string(up[axis] > 0 ? "-" : "+") + "xyz"[axis];
    const auto path = testing::tamperedCopy(
        good, "up_face", [&](H5::H5File& f) { testing::writeStringAttribute(f, "/world/goal", "up_face", wanted); });
    const BothReports both = checkBoth(path);
    bothReject(both, K::kGoal, verify::ViolationKind::kGoal);
    const crosscheck::Violation& missed = firstOf(both.independent, K::kGoal);
    CHECK(missed.subject == "goal up face");
    CHECK_THAT(missed.message, Contains(ends_up + " face is up") && Contains(wanted));
  }
}

TEST_CASE(
    "a run with the independent verifier as its solution check: plans pass it, a tampered plan is refused as verify "
    "refuses it",
    "[crosscheck]") {
  run::RunChoices choices;
  choices.seed = 1;
  choices.threads = 1;
  choices.time_limit = 600.0;
  choices.verifier = run::SolutionVerifier::kIndependent;
  const Scenario scenario = loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / "benchmark1.yaml");
  const run::Run independent(scenario, choices);
  const run::RunOutcome outcome = independent.solve({}, "test_crosscheck");
  REQUIRE(outcome.status == planning::PlannerStatus::kSolved);
  choices.verifier = run::SolutionVerifier::kFast;
  const run::Run fast(scenario, choices);

  // The plan found, as the planner hands it to its check.
  const TrajectoryData& tr = outcome.result.trajectory;
  planning::PlannedPath path;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(tr.size()); ++k)
    path.samples.push_back({tr.t[k], tr.mode[static_cast<std::size_t>(k)], tr.q.row(k).transpose(),
                            tr.qd.row(k).transpose(), tr.u.row(k).transpose(), tr.object_pose.row(k).transpose(),
                            tr.object_twist.row(k).transpose()});
  CHECK_FALSE(independent.options().check_solution(path).has_value());
  CHECK_FALSE(fast.options().check_solution(path).has_value());

  path.samples[60].object_pose[0] += 0.05;  // the cube teleports
  const std::optional<planning::SolutionDefect> refused = independent.options().check_solution(path);
  REQUIRE(refused.has_value());
  CHECK(refused->t == tr.t[60]);
  CHECK_THAT(refused->finding, Catch::Matchers::StartsWith("object_continuity: ") && Contains("teleport"));
  const std::optional<planning::SolutionDefect> also = fast.options().check_solution(path);
  REQUIRE(also.has_value());
  CHECK(also->t == refused->t);
  CHECK_THAT(also->finding, Catch::Matchers::StartsWith("object_continuity: "));
  CHECK(std::string(run::verifierName(run::SolutionVerifier::kIndependent)) == "independent");
  CHECK(run::verifierNamed("fast") == run::SolutionVerifier::kFast);
  CHECK_FALSE(run::verifierNamed("slow").has_value());
}

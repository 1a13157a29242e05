// Every constraint model of the controllers checked the same way, against finite differences of
// itself, in the manner of Crocoddyl's model tests: createData, calc at random states, then
//   - the rows that addToQp adds have the input coefficients of the model's residual Jacobian,
//   - that Jacobian is ∂ṙ/∂q̇ (central differences of the rate in each joint velocity),
//   - the rate is the derivative of the residual along the motion at u = 0 (a belt carries a
//     resting cube; a held one moves with its gripper); for a residual with kinks (the distance
//     of two polytopes, where the closest features change) the derivative of one side,
//   - the drift is the derivative of the rate along the same motion,
// matching components by label from state to state. A deliberately broken Jacobian entry fails it.
// The models without residual rows have their own oracle here: the torque rows against recursive
// Newton-Euler, the joint-limit bounds against braking, surface contact against the belt.

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <functional>
#include <map>
#include <random>

#include "../../lib/src/control/constraints/collision_barrier.hpp"
#include "../../lib/src/control/constraints/grasp_pose.hpp"
#include "../../lib/src/control/constraints/joint_limits.hpp"
#include "../../lib/src/control/constraints/placement.hpp"
#include "../../lib/src/control/constraints/surface_contact.hpp"
#include "../../lib/src/control/constraints/torque_limits.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;
using namespace dcgplan::control;

// A named namespace: the unity build compiles this file with test_controllers.cpp.
namespace model_checks {

Scenario scenarioOf(int k) {
  return loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" /
                      ("benchmark" + std::to_string(k) + ".yaml"));
}

using Prepare = std::function<void(ConstraintData&)>;  // sets a phase in fresh data, before calc

// A model's residual terms at `state`: evaluated, fresh data, calc.
ResidualTerms termsAt(const System& system, Worker::Impl& worker, const ConstraintModel& model, State state,
                      const Prepare& prepare) {
  worker.evaluate(state);
  const StepContext context(system, worker, state, system.scenario().controller);
  const std::unique_ptr<ConstraintData> data = model.createData(system);
  if (prepare) prepare(*data);
  model.calc(context, *data);
  return model.residualTerms(context, *data);
}

// `state` moved by h seconds at u = 0: q by h q̇, a resting cube with its surface.
State moved(const System& system, const State& state, double h) {
  State out = state;
  out.q += h * state.qd;
  out.t += h;
  if (system.robotOfMode(state.mode) < 0)
    out.object_pose.translation() +=
        h * system.scenario().surfaces[static_cast<std::size_t>(system.surfaceOfMode(state.mode))].velocity;
  return out;
}

Eigen::Matrix3d exponential(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  return angle < 1e-300 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// (after - before) / span, component by component; a rotation vector's block as the rotation
// from before to after, log(exp(after) exp(before)ᵀ).
Eigen::VectorXd difference(const ResidualTerms& layout, const Eigen::VectorXd& after, const Eigen::VectorXd& before,
                           double span) {
  Eigen::VectorXd d = (after - before) / span;
  for (Eigen::Index k : layout.rotations) {
    const Eigen::AngleAxisd turn(exponential(after.segment<3>(k)) * exponential(before.segment<3>(k)).transpose());
    d.segment<3>(k) = turn.angle() * turn.axis() / span;
  }
  return d;
}

// The largest error of a model's terms, relative to its tolerance (pass: at most 1), and where.
struct Report {
  double worst = 0.0;
  std::string where;
  int compared = 0;
  void compare(const std::string& what, double model, double numeric, double scale) {
    if (!std::isfinite(model) || !std::isfinite(numeric)) return;
    ++compared;
    const double error = std::abs(model - numeric) / (1e-5 + 1e-4 * scale);
    if (error > worst) {
      worst = error;
      where = what + ": model " + std::to_string(model) + ", finite differences " + std::to_string(numeric);
    }
  }
};

// The finite-difference check of one model at one state (see the top of the file).
// `h`: the step of the differences along the motion (distances are exact to about 1e-10 m).
Report checkModel(const System& system, Worker::Impl& worker, ConstraintModel& model, const State& state,
                  const Prepare& prepare = {}, double h = 1e-6) {
  const int J = system.numJoints();
  Report report;
  const ResidualTerms terms = termsAt(system, worker, model, state, prepare);
  const Eigen::Index n = static_cast<Eigen::Index>(terms.labels.size());
  REQUIRE(terms.value.size() == n);
  REQUIRE(terms.rate.size() == n);
  REQUIRE(terms.drift.size() == n);
  REQUIRE(terms.jacobian.rows() == n);
  REQUIRE(terms.jacobian.cols() == J);

  // The rows that go into the QP are the terms' Jacobian.
  {
    State evaluated = state;
    worker.evaluate(evaluated);
    const StepContext context(system, worker, evaluated, system.scenario().controller);
    const std::unique_ptr<ConstraintData> data = model.createData(system);
    if (prepare) prepare(*data);
    model.calc(context, *data);
    StepQp qp;
    qp.resize(J, J + model.slackCount());
    model.setFirstSlack(J);
    qp.begin();
    model.addToQp(context, *data, qp);
    REQUIRE(qp.rows == n);
    for (Eigen::Index k = 0; k < n; ++k)
      for (int i = 0; i < J; ++i)
        report.compare("row of " + terms.labels[static_cast<std::size_t>(k)] + ", joint " + std::to_string(i),
                       qp.A(k, i), terms.jacobian(k, i), terms.jacobian.row(k).cwiseAbs().maxCoeff());
  }

  // Components of the terms at another state, by label.
  const auto matched = [&](const ResidualTerms& other, const Eigen::VectorXd ResidualTerms::*field,
                           Eigen::VectorXd& out) {
    std::map<std::string, Eigen::Index> index;
    for (std::size_t k = 0; k < other.labels.size(); ++k) index[other.labels[k]] = static_cast<Eigen::Index>(k);
    out = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index k = 0; k < n; ++k)
      if (auto it = index.find(terms.labels[static_cast<std::size_t>(k)]); it != index.end())
        out[k] = (other.*field)[it->second];
  };
  Eigen::VectorXd plus, minus;

  // ∂ṙ/∂q̇, column by column.
  for (int i = 0; i < J; ++i) {
    State up = state, down = state;
    up.qd[i] += h;
    down.qd[i] -= h;
    matched(termsAt(system, worker, model, up, prepare), &ResidualTerms::rate, plus);
    matched(termsAt(system, worker, model, down, prepare), &ResidualTerms::rate, minus);
    const Eigen::VectorXd numeric = (plus - minus) / (2 * h);
    for (Eigen::Index k = 0; k < n; ++k)
      report.compare("Jacobian of " + terms.labels[static_cast<std::size_t>(k)] + ", joint " + std::to_string(i),
                     terms.jacobian(k, i), numeric[k], terms.jacobian.row(k).cwiseAbs().maxCoeff());
  }

  // ṙ and r̈(u = 0) along the motion.
  const ResidualTerms ahead = termsAt(system, worker, model, moved(system, state, h), prepare);
  const ResidualTerms behind = termsAt(system, worker, model, moved(system, state, -h), prepare);
  matched(ahead, &ResidualTerms::value, plus);
  matched(behind, &ResidualTerms::value, minus);
  const Eigen::VectorXd value_rate = difference(terms, plus, minus, 2 * h);
  const Eigen::VectorXd plus_value = plus, minus_value = minus;
  matched(ahead, &ResidualTerms::rate, plus);
  matched(behind, &ResidualTerms::rate, minus);
  const Eigen::VectorXd rate_rate = (plus - minus) / (2 * h);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::string& label = terms.labels[static_cast<std::size_t>(k)];
    if (std::isfinite(terms.value[k])) {
      double numeric = value_rate[k];
      if (terms.kinks) {  // where the closest features change, the rate is one side's derivative
        for (double one_sided : {(plus_value[k] - terms.value[k]) / h, (terms.value[k] - minus_value[k]) / h})
          if (std::abs(one_sided - terms.rate[k]) < std::abs(numeric - terms.rate[k])) numeric = one_sided;
      }
      report.compare("rate of " + label, terms.rate[k], numeric, std::abs(terms.rate[k]));
    }
    report.compare("drift of " + label, terms.drift[k], rate_rate[k], std::abs(terms.drift[k]));
  }
  return report;
}

// A model whose rows and terms both carry one wrong Jacobian entry: consistent with each other,
// wrong against the finite differences (the test of the test).
class BrokenJacobian final : public ConstraintModel {
 public:
  BrokenJacobian(const ConstraintModel& inner, int joint, double offset)
      : inner_(inner), joint_(joint), offset_(offset) {}
  int slackCount() const override { return inner_.slackCount(); }
  double slackWeight() const override { return inner_.slackWeight(); }
  std::unique_ptr<ConstraintData> createData(const System& system) const override { return inner_.createData(system); }
  void calc(const StepContext& context, ConstraintData& data) const override { inner_.calc(context, data); }
  void addToQp(const StepContext& context, ConstraintData& data, StepQp& qp) const override {
    const int first = qp.rows;
    const_cast<ConstraintModel&>(inner_).setFirstSlack(firstSlack());
    inner_.addToQp(context, data, qp);
    if (qp.rows > first) qp.A(first, joint_) += offset_;
  }
  ResidualTerms residualTerms(const StepContext& context, const ConstraintData& data) const override {
    ResidualTerms terms = inner_.residualTerms(context, data);
    if (terms.jacobian.rows() > 0) terms.jacobian(0, joint_) += offset_;
    return terms;
  }

 private:
  const ConstraintModel& inner_;
  int joint_;
  double offset_;
};

// Random states around `base`: joints moved by N(0, spread) within their limits, random joint
// velocities. A held cube moves with its gripper (evaluate), a resting one stays.
class StateSampler {
 public:
  StateSampler(const System& system, std::uint64_t seed) : system_(system), rng_(seed) {}
  State near(const State& base, double spread) {
    State s = base;
    for (int i = 0; i < system_.numJoints(); ++i) {
      const double lo = system_.positionLower()[i] + 0.05, hi = system_.positionUpper()[i] - 0.05;
      s.q[i] = std::clamp(base.q[i] + spread * normal_(rng_), lo, hi);
      s.qd[i] = 0.5 * system_.velocityLimit()[i] * normal_(rng_);
    }
    return s;
  }

 private:
  const System& system_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// A grasps the cube from the table (benchmark 1, palm on +z): a held state.
State heldByA(const System& system, Worker& worker) {
  const SimulationResult grasp =
      simulateController(system, worker, startState(system), Controller::transition(system.graph().find("A", 4)));
  REQUIRE(grasp.outcome == Outcome::kSwitched);
  return grasp.final_state;
}

ControllerParameters noFailFast(const System& system) {
  ControllerParameters params = system.scenario().controller;
  params.fail_fast = false;  // every grasp and placement is made wherever the arms are
  return params;
}

// A benchmark's system with a worker, a state sampler and controller parameters without fail-fast.
struct Cell {
  Cell(int benchmark, std::uint64_t seed)
      : scenario(scenarioOf(benchmark)), system(scenario), worker(system), sampler(system, seed),
        params(noFailFast(system)) {}
  const Scenario scenario;
  const System system;
  Worker worker;
  StateSampler sampler;
  const ControllerParameters params;
};

void requirePass(const Report& report, int at_least) {
  INFO(report.where);
  CHECK(report.worst <= 1.0);
  CHECK(report.compared >= at_least);
}

}  // namespace model_checks

using namespace model_checks;

TEST_CASE("constraint models: collision barriers match finite differences of the signed distances") {
  const Scenario scenario = scenarioOf(1);
  const System system(scenario);
  Worker worker(system);
  Worker::Impl& w = worker.impl();
  w.scene.setAccuracy(1e-10);  // distances exact enough to difference
  StateSampler sampler(system, 1);
  const State rest = startState(system), held = heldByA(system, worker);
  int rows = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const State state = sampler.near(trial % 2 ? held : rest, 0.25);
    CollisionBarrier barrier(-1, w.pairs.size());
    const Report report = checkModel(system, w, barrier, state, {}, 1e-4);
    INFO("trial " << trial);
    requirePass(report, 0);
    rows += static_cast<int>(termsAt(system, w, barrier, state, {}).labels.size());
  }
  CHECK(rows >= 12);  // pairs within the activation distance were there to check
}

TEST_CASE("constraint models: grasp poses from the table, in a hand-over and from the belt match finite differences") {
  SECTION("from the table, both approach phases") {
    Cell cell(1, 2);
    auto& [scenario, system, worker, sampler, params] = cell;
    for (int trial = 0; trial < 8; ++trial) {
      const State state = sampler.near(startState(system), 0.3);
      Outcome failure{};
      const std::unique_ptr<GraspPose> grasp =
          GraspPose::make(system, worker.impl(), state, system.graph().find("A", 4), params, failure);
      REQUIRE(grasp);
      const int phase = trial % 2;
      const Report report = checkModel(system, worker.impl(), *grasp, state,
                                       [phase](ConstraintData& d) { static_cast<GraspPoseData&>(d).phase = phase; });
      INFO("trial " << trial << ", phase " << phase);
      requirePass(report, 6 * 14 + 12);
    }
  }
  SECTION("a hand-over from A to B: the target moves with A's gripper") {
    Cell cell(1, 3);
    auto& [scenario, system, worker, sampler, params] = cell;
    const State held = heldByA(system, worker);
    for (int trial = 0; trial < 6; ++trial) {
      const State state = sampler.near(held, 0.3);
      Outcome failure{};
      const std::unique_ptr<GraspPose> grasp =
          GraspPose::make(system, worker.impl(), state, system.graph().find("B", 5), params, failure);
      REQUIRE(grasp);
      INFO("trial " << trial);
      requirePass(checkModel(system, worker.impl(), *grasp, state), 6 * 14 + 9);
    }
  }
  SECTION("from the moving belt of benchmark 5") {
    Cell cell(5, 4);
    auto& [scenario, system, worker, sampler, params] = cell;
    const State start = startState(system);
    REQUIRE(scenario.surfaces[static_cast<std::size_t>(system.surfaceOfMode(start.mode))].velocity.norm() > 0.0);
    int checked = 0;
    for (int to : system.graph().neighbours(start.mode)) {
      const State state = sampler.near(start, 0.3);
      Outcome failure{};
      const std::unique_ptr<GraspPose> grasp = GraspPose::make(system, worker.impl(), state, to, params, failure);
      if (!grasp) continue;  // no grasp fits that face from where the hand is
      INFO("grasp mode " << system.graph().mode(to).name);
      requirePass(checkModel(system, worker.impl(), *grasp, state), 6 * system.numJoints() + 12);
      ++checked;
    }
    CHECK(checked >= 2);
  }
}

TEST_CASE("constraint models: placements match finite differences of height, tilt and the damped velocities") {
  Cell cell(1, 5);
  auto& [scenario, system, worker, sampler, params] = cell;
  const State held = heldByA(system, worker);
  const int table = system.graph().find("table", 5);
  int checked = 0;
  for (int trial = 0; trial < 12 && checked < 6; ++trial) {
    State state = sampler.near(held, 0.15);
    worker.impl().evaluate(state);  // the cube where A's gripper has it
    Outcome failure{};
    const std::unique_ptr<Placement> placement = Placement::make(system, state, table, params, failure);
    if (!placement) continue;  // the cube is not over the table there
    INFO("trial " << trial);
    requirePass(checkModel(system, worker.impl(), *placement, state), 6 * 14 + 9);
    ++checked;
  }
  CHECK(checked >= 4);
}

TEST_CASE("constraint models: a broken Jacobian entry fails the check (the test of the test)") {
  Cell cell(1, 6);
  auto& [scenario, system, worker, sampler, params] = cell;
  const State state = sampler.near(startState(system), 0.3);
  Outcome failure{};
  const std::unique_ptr<GraspPose> grasp =
      GraspPose::make(system, worker.impl(), state, system.graph().find("A", 4), noFailFast(system), failure);
  REQUIRE(grasp);
  CHECK(checkModel(system, worker.impl(), *grasp, state).worst <= 1.0);
  BrokenJacobian broken(*grasp, 2, 0.01);
  const Report report = checkModel(system, worker.impl(), broken, state);
  CHECK(report.worst > 1.0);
  CHECK(report.where.find("Jacobian of x, joint 2") != std::string::npos);

  // The same for a barrier row, at a state with pairs near contact.
  worker.impl().scene.setAccuracy(1e-10);
  CollisionBarrier barrier(-1, worker.impl().pairs.size());
  int broken_rows = 0;
  for (int trial = 0; trial < 12 && broken_rows == 0; ++trial) {
    const State near = sampler.near(startState(system), 0.25);
    if (termsAt(system, worker.impl(), barrier, near, {}).labels.empty()) continue;
    const int joint = 1;
    CHECK(checkModel(system, worker.impl(), barrier, near, {}, 1e-4).worst <= 1.0);
    BrokenJacobian broken_barrier(barrier, joint, 0.01);
    const Report barrier_report = checkModel(system, worker.impl(), broken_barrier, near, {}, 1e-4);
    CHECK(barrier_report.worst > 1.0);
    CHECK(barrier_report.where.find("Jacobian of") != std::string::npos);
    ++broken_rows;
  }
  CHECK(broken_rows == 1);
}

TEST_CASE("constraint models: torque rows are the mass matrix and bias torques of recursive Newton-Euler") {
  // τ = M(q) u + h(q, q̇): the rows' coefficients against central differences of inverse dynamics
  // in u (the model takes M from the composite-rigid-body algorithm), their bounds ±limit - h, and
  // a joint without a row within its limit at the worst acceleration the bounds allow.
  Scenario scenario = scenarioOf(3);
  REQUIRE(scenario.controller.torque_limits);
  for (RobotSpec& robot : scenario.robots) robot.effort_limit *= 0.1;  // so that some rows are needed
  const Scenario benchmark3 = scenarioOf(3);
  const System strong(benchmark3);
  Worker strong_worker(strong);
  const State held = heldByA(strong, strong_worker);  // grasped with the motors of benchmark 3
  const System system(scenario);
  Worker worker(system);
  StateSampler sampler(system, 7);
  const double kept = 1.0 - scenario.controller.torque_margin;
  int rows_checked = 0, skipped_checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    State state = sampler.near(trial % 2 ? held : startState(system), 0.3);
    Worker::Impl& w = worker.impl();
    w.evaluate(state);
    const StepContext context(system, w, state, scenario.controller);
    TorqueLimits model;
    const std::unique_ptr<ConstraintData> data = model.createData(system);
    model.calc(context, *data);
    StepQp qp;
    qp.resize(system.numJoints(), system.numJoints());
    qp.begin();
    model.addToQp(context, *data, qp);
    int row = 0;
    const int holder = system.robotOfMode(state.mode);
    for (int r = 0; r < static_cast<int>(system.robots().size()); ++r) {
      const RobotSystem& robot = system.robot(r);
      kinematics::DynamicsData dynamics(*robot.model);
      const kinematics::Payload payload = r == holder ? kinematics::heldPayload(robot.tool_link, scenario.object.mass,
                                                                                scenario.object.inertia(), state.grasp)
                                                      : kinematics::Payload{};
      const auto& kin = w.kinematics[static_cast<std::size_t>(r)];
      const auto tau = [&](const Eigen::VectorXd& u) {
        kinematics::inverseDynamics(*robot.model, kin, dynamics, u, kinematics::kStandardGravity, &payload);
        return Eigen::VectorXd(dynamics.tau);
      };
      const Eigen::VectorXd bias = tau(Eigen::VectorXd::Zero(robot.nq));
      Eigen::MatrixXd M(robot.nq, robot.nq);
      for (int j = 0; j < robot.nq; ++j) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(robot.nq);
        e[j] = 1.0;
        M.col(j) = (tau(e) - tau(-e)) / 2.0;  // exact: τ is affine in u
      }
      const Eigen::VectorXd amax = system.accelerationLimit().segment(robot.offset, robot.nq);
      for (int i = 0; i < robot.nq; ++i) {
        const double limit = kept * robot.spec->effort_limit[i];
        // The largest |τ_i| over the accelerations the bounds allow is at u = ±sign(M_i) a_max.
        const Eigen::VectorXd worst_u = M.row(i).transpose().cwiseSign().cwiseProduct(amax);
        if (std::max(std::abs(tau(worst_u)[i]), std::abs(tau(-worst_u)[i])) <= limit * (1 - 1e-12)) {
          ++skipped_checked;  // no row needed: within the limit for every u the bounds allow
          continue;
        }
        INFO("robot " << r << " joint " << i);
        REQUIRE(row < qp.rows);
        CHECK((qp.A.row(row).segment(robot.offset, robot.nq) - M.row(i)).cwiseAbs().maxCoeff() <
              1e-9 * (1 + M.row(i).cwiseAbs().maxCoeff()));
        CHECK(qp.lA[row] == Approx(-limit - bias[i]).margin(1e-9));
        CHECK(qp.uA[row] == Approx(limit - bias[i]).margin(1e-9));
        ++row;
        ++rows_checked;
      }
    }
    CHECK(row == qp.rows);  // no row the oracle does not account for
  }
  CHECK(rows_checked >= 6);
  CHECK(skipped_checked >= 6);
}

TEST_CASE("constraint models: joint-limit bounds let every joint brake before its limit margin") {
  // From random states, including fast ones near the limits: after a step at either bound, the
  // joint can still stop before its margin at the braking fraction of its acceleration limit, and
  // the bounds stay within the acceleration limits.
  const Scenario scenario = scenarioOf(1);
  const System system(scenario);
  Worker worker(system);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = scenario.controller.dt;
  JointLimits model;
  const std::unique_ptr<ConstraintData> data = model.createData(system);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    State state = startState(system);
    const Eigen::VectorXd& lower = system.positionLower();
    const Eigen::VectorXd& upper = system.positionUpper();
    const Eigen::VectorXd& margin = system.limitMargin();
    for (int i = 0; i < system.numJoints(); ++i) {
      // Anywhere within the margins, towards a limit at a speed it can still stop from.
      const double lo = lower[i] + margin[i], hi = upper[i] - margin[i];
      state.q[i] = lo + (hi - lo) * unit(rng);
      const double brake = tuning::kBrakingFraction * system.accelerationLimit()[i];
      const double room_up = hi - state.q[i], room_down = state.q[i] - lo;
      const double v_up = std::min(system.velocityLimit()[i], std::sqrt(2 * brake * room_up));
      const double v_down = std::min(system.velocityLimit()[i], std::sqrt(2 * brake * room_down));
      state.qd[i] = -v_down + (v_up + v_down) * unit(rng);
    }
    worker.impl().evaluate(state);
    const StepContext context(system, worker.impl(), state, scenario.controller);
    StepQp qp;
    qp.resize(system.numJoints(), system.numJoints());
    qp.begin();
    model.addToQp(context, *data, qp);
    for (int i = 0; i < system.numJoints(); ++i) {
      const double amax = system.accelerationLimit()[i], brake = tuning::kBrakingFraction * amax;
      CHECK(qp.lb[i] <= qp.ub[i]);
      CHECK(qp.lb[i] >= -amax - 1e-9);
      CHECK(qp.ub[i] <= amax + 1e-9);
      // Where the joint stops, braking after one step at u; the upper bound decides the upper
      // side, the lower bound the lower one. Only where the full acceleration limit already
      // brakes (a state too fast to save) is the margin not kept.
      const auto stop = [&](double u) {
        const double q = state.q[i] + state.qd[i] * dt + 0.5 * u * dt * dt, qd = state.qd[i] + u * dt;
        return q + qd * std::abs(qd) / (2 * brake);
      };
      if (qp.ub[i] > -amax) {
        CHECK(stop(qp.ub[i]) <= upper[i] - margin[i] + 1e-9);
        ++checked;
      }
      if (qp.lb[i] < amax) {
        CHECK(stop(qp.lb[i]) >= lower[i] + margin[i] - 1e-9);
        ++checked;
      }
    }
  }
  CHECK(checked > 10000);
}

TEST_CASE("constraint models: surface contact carries a resting cube with the belt and loses it past the belt's end") {
  const Scenario scenario = scenarioOf(5);
  const System system(scenario);
  Worker worker(system);
  State state = startState(system);
  const int surface = system.surfaceOfMode(state.mode);
  const SurfaceSpec& belt = scenario.surfaces[static_cast<std::size_t>(surface)];
  REQUIRE(belt.velocity.norm() > 0.0);
  SurfaceContact model(surface);
  const std::unique_ptr<ConstraintData> data = model.createData(system);
  const Eigen::Vector3d start = state.object_pose.translation();
  const double dt = scenario.controller.dt;
  int steps = 0;
  for (;; ++steps) {
    worker.impl().evaluate(state);
    const StepContext context(system, worker.impl(), state, scenario.controller);
    model.calc(context, *data);
    CHECK(state.object_twist.head<3>() == belt.velocity);
    if (model.violation(context, *data)) break;
    REQUIRE(steps < 100000);
    model.advance(system, state, dt);
  }
  CHECK((state.object_pose.translation() - (start + steps * dt * belt.velocity)).norm() < 1e-9);
  CHECK(!belt.isOver(state.object_pose.translation()));
  CHECK(belt.isOver(state.object_pose.translation() - dt * belt.velocity));  // lost at the first step past the end
}

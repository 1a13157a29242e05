// The timed line of the random controller (lib/src/control/joint_profile.hpp): never faster than
// the one-joint minimum-time profiles worked out by hand allow, and at every instant some joint at
// one of its bounds (so no line within the bounds is faster).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "../../lib/src/control/joint_profile.hpp"

using dcgplan::control::JointProfile;

namespace {

// The shortest time one joint needs for `distance` from rest to rest within the bounds.
double oneJointTime(double distance, double velocity, double acceleration) {
  if (distance >= velocity * velocity / acceleration) return distance / velocity + velocity / acceleration;
  return 2.0 * std::sqrt(distance / acceleration);
}

}  // namespace

TEST_CASE("a timed line is as fast as its bounds allow, keeps every bound and ends at rest on the target") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-2.5, 2.5), bound(0.5, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 7;
    Eigen::VectorXd start(n), target(n), velocity(n), acceleration(n);
    for (int i = 0; i < n; ++i) {
      start[i] = angle(rng);
      target[i] = trial % 5 == 0 ? start[i] + 0.01 * angle(rng) : angle(rng);  // short moves: no cruise
      velocity[i] = bound(rng);
      acceleration[i] = 4.0 * bound(rng);
    }
    const JointProfile profile(start, target, velocity, acceleration);
    double slowest = 0.0;
    for (int i = 0; i < n; ++i)
      slowest = std::max(slowest, oneJointTime(std::abs(target[i] - start[i]), velocity[i], acceleration[i]));
    INFO("trial " << trial);
    CHECK(profile.duration() >= slowest * (1 - 1e-9));  // no joint can be faster alone

    JointProfile::Point p;
    profile.at(-1.0, p);
    CHECK(p.q == start);
    CHECK(p.qd.isZero());
    profile.at(profile.duration() + 1.0, p);
    CHECK(p.q == target);
    CHECK(p.qd.isZero());
    CHECK(p.qdd.isZero());
    profile.at(profile.duration(), p);
    CHECK((p.q - target).cwiseAbs().maxCoeff() < 1e-12);

    // Within the bounds everywhere, the velocity the rate of the position, the acceleration the
    // rate of the velocity (central differences), and every joint on one straight line.
    const double h = 1e-6;
    for (int k = 1; k < 50; ++k) {
      const double t = profile.duration() * k / 50.0;
      profile.at(t, p);
      CHECK((p.qd.cwiseAbs().array() <= velocity.array() * (1 + 1e-9)).all());
      CHECK((p.qdd.cwiseAbs().array() <= acceleration.array() * (1 + 1e-9)).all());
      JointProfile::Point ahead, behind;
      profile.at(t + h, ahead);
      profile.at(t - h, behind);
      CHECK(((ahead.q - behind.q) / (2 * h) - p.qd).cwiseAbs().maxCoeff() < 1e-5);
      const bool at_a_corner = (ahead.qdd - behind.qdd).norm() > 1e-9;
      if (!at_a_corner) CHECK(((ahead.qd - behind.qd) / (2 * h) - p.qdd).cwiseAbs().maxCoeff() < 1e-4);
      const double at_bound = std::max((p.qd.array() / velocity.array()).abs().maxCoeff(),
                                       (p.qdd.array() / acceleration.array()).abs().maxCoeff());
      if (!at_a_corner) CHECK(at_bound == Approx(1.0).epsilon(1e-9));  // time-optimal along the line
      const Eigen::VectorXd along = p.q - start;
      const double s =
          (target - start).squaredNorm() > 0 ? along.dot(target - start) / (target - start).squaredNorm() : 0.0;
      CHECK((along - s * (target - start)).cwiseAbs().maxCoeff() < 1e-9);
      CHECK(s >= -1e-12);
      CHECK(s <= 1.0 + 1e-12);
    }
  }
  const Eigen::VectorXd here = Eigen::VectorXd::Constant(3, 0.4);
  CHECK(JointProfile(here, here, Eigen::VectorXd::Ones(3), Eigen::VectorXd::Ones(3)).duration() == 0.0);
}

#include "spaces.hpp"

#include <algorithm>
#include <cmath>

namespace dcgplan::planning::ompl_adapter {

namespace {

const ControllerStateSpace::StateType& stateOf(const ompl::base::State* state) {
  return *static_cast<const ControllerStateSpace::StateType*>(state);
}
ControllerStateSpace::StateType& stateOf(ompl::base::State* state) {
  return *static_cast<ControllerStateSpace::StateType*>(state);
}

}  // namespace

ObjectBounds ObjectBounds::of(const control::System& system) {
  const Scenario& scenario = system.scenario();
  Eigen::AlignedBox3d box;
  box.extend(scenario.goal.position_min);
  box.extend(scenario.goal.position_max);
  for (const SurfaceSpec& surface : scenario.surfaces)
    for (const double sx : {-0.5, 0.5})
      for (const double sy : {-0.5, 0.5})
        box.extend(surface.pose * Eigen::Vector3d(sx * surface.extent.x(), sy * surface.extent.y(), 0.0));
  const double headroom = box.sizes().head<2>().norm() / 2;
  return {box.min(), box.max() + Eigen::Vector3d(0, 0, headroom)};
}

ControllerStateSpace::ControllerStateSpace(const control::System& system, std::uint64_t seed)
    : system_(system), bounds_(ObjectBounds::of(system)), seed_(seed) {
  setName("dcgplan");
}

unsigned int ControllerStateSpace::getDimension() const {
  // q, q̇, t, the cube's pose (7) and the mode
  return static_cast<unsigned int>(2 * system_.numJoints() + 9);
}

double ControllerStateSpace::getMaximumExtent() const {
  return (system_.positionUpper() - system_.positionLower()).norm() +
         kObjectWeight * (bounds_.upper - bounds_.lower).norm() + kModePenalty;
}

ompl::base::State* ControllerStateSpace::allocState() const {
  auto* state = new StateType();
  state->state.q = Eigen::VectorXd::Zero(system_.numJoints());
  state->state.qd = Eigen::VectorXd::Zero(system_.numJoints());
  return state;
}

void ControllerStateSpace::copyState(ompl::base::State* destination, const ompl::base::State* source) const {
  StateType& to = stateOf(destination);
  const StateType& from = stateOf(source);
  to.state = from.state;
  to.reached_by = from.reached_by;
  to.valid = from.valid;
}

double ControllerStateSpace::distance(const ompl::base::State* a, const ompl::base::State* b) const {
  const control::State& x = stateOf(a).state;
  const control::State& y = stateOf(b).state;
  return (x.q - y.q).norm() + kObjectWeight * (x.object_pose.translation() - y.object_pose.translation()).norm() +
         (x.mode == y.mode ? 0.0 : kModePenalty);
}

bool ControllerStateSpace::equalStates(const ompl::base::State* a, const ompl::base::State* b) const {
  const control::State& x = stateOf(a).state;
  const control::State& y = stateOf(b).state;
  return x.mode == y.mode && x.t == y.t && x.q == y.q && x.qd == y.qd && x.object_pose.isApprox(y.object_pose, 0.0);
}

void ControllerStateSpace::interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                                       ompl::base::State* state) const {
  copyState(state, t < 0.5 ? from : to);
}

ompl::base::StateSamplerPtr ControllerStateSpace::allocDefaultStateSampler() const {
  return std::make_shared<ControllerStateSampler>(this);
}

void ControllerStateSpace::registerProjections() {
  registerDefaultProjection(std::make_shared<CubeAndModeProjection>(this));
}

ControllerStateSampler::ControllerStateSampler(const ControllerStateSpace* space)
    : StateSampler(space), system_(space->system()), bounds_(space->objectBounds()), rng_(space->nextSeed()) {}

void ControllerStateSampler::sampleUniform(ompl::base::State* state) {
  control::State& s = stateOf(state).state;
  s.mode = std::uniform_int_distribution<int>(0, system_.graph().numModes() - 1)(rng_);
  s.q.resize(system_.numJoints());
  for (Eigen::Index j = 0; j < s.q.size(); ++j)
    s.q[j] = std::uniform_real_distribution<double>(system_.positionLower()[j], system_.positionUpper()[j])(rng_);
  s.qd = Eigen::VectorXd::Zero(system_.numJoints());
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(bounds_.lower[k], bounds_.upper[k])(rng_);
  s.object_pose = Pose::Identity();
  s.object_pose.translation() = p;
  stateOf(state).valid = true;
}

void ControllerStateSampler::sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                                               double distance) {
  // Each joint and each coordinate of the cube within `distance` (its share of it) of `near`'s, the same mode.
  const control::State& centre = stateOf(near).state;
  control::State& s = stateOf(state).state;
  s = centre;
  for (Eigen::Index j = 0; j < s.q.size(); ++j)
    s.q[j] = std::clamp(centre.q[j] + std::uniform_real_distribution<double>(-distance, distance)(rng_),
                        system_.positionLower()[j], system_.positionUpper()[j]);
  const double reach = distance / ControllerStateSpace::kObjectWeight;
  for (int k = 0; k < 3; ++k)
    s.object_pose.translation()[k] += std::uniform_real_distribution<double>(-reach, reach)(rng_);
  stateOf(state).valid = true;
}

void ControllerStateSampler::sampleGaussian(ompl::base::State* state, const ompl::base::State* mean, double std_dev) {
  const control::State& centre = stateOf(mean).state;
  control::State& s = stateOf(state).state;
  s = centre;
  std::normal_distribution<double> joint(0.0, std_dev), cube(0.0, std_dev / ControllerStateSpace::kObjectWeight);
  for (Eigen::Index j = 0; j < s.q.size(); ++j)
    s.q[j] = std::clamp(centre.q[j] + joint(rng_), system_.positionLower()[j], system_.positionUpper()[j]);
  for (int k = 0; k < 3; ++k) s.object_pose.translation()[k] += cube(rng_);
  stateOf(state).valid = true;
}

CubeAndModeProjection::CubeAndModeProjection(const ControllerStateSpace* space) : ProjectionEvaluator(space) {
  const ObjectBounds& box = space->objectBounds();
  ompl::base::RealVectorBounds bounds(4);
  for (unsigned k = 0; k < 3; ++k) {
    bounds.low[k] = box.lower[k];
    bounds.high[k] = box.upper[k];
  }
  bounds.low[3] = -0.5;
  bounds.high[3] = space->system().graph().numModes() - 0.5;
  setBounds(bounds);
}

void CubeAndModeProjection::project(const ompl::base::State* state, Eigen::Ref<Eigen::VectorXd> projection) const {
  const control::State& s = stateOf(state).state;
  projection.head<3>() = s.object_pose.translation();
  projection[3] = s.mode;
}

void CubeAndModeProjection::defaultCellSizes() {
  // A twentieth of the cube's box along each axis; one cell per mode.
  const ompl::base::RealVectorBounds& bounds = getBounds();
  cellSizes_.assign(4, 1.0);
  for (unsigned k = 0; k < 3; ++k) cellSizes_[k] = (bounds.high[k] - bounds.low[k]) / 20.0;
}

ControllerControlSpace::ControllerControlSpace(const std::shared_ptr<ControllerStateSpace>& space, std::uint64_t seed)
    : ControlSpace(space), seed_(seed) {
  setName("dcgplan-controllers");
}

void ControllerControlSpace::copyControl(ompl::control::Control* destination,
                                         const ompl::control::Control* source) const {
  static_cast<ControlType*>(destination)->recipe = static_cast<const ControlType*>(source)->recipe;
}

bool ControllerControlSpace::equalControls(const ompl::control::Control* a, const ompl::control::Control* b) const {
  return static_cast<const ControlType*>(a)->recipe == static_cast<const ControlType*>(b)->recipe;
}

void ControllerControlSpace::nullControl(ompl::control::Control* control) const {
  static_cast<ControlType*>(control)->recipe = {};
}

ompl::control::ControlSamplerPtr ControllerControlSpace::allocDefaultControlSampler() const {
  return std::make_shared<ControllerControlSampler>(this, seed_ * 0xBF58476D1CE4E5B9ull + ++samplers_made_);
}

void ControllerControlSampler::sample(ompl::control::Control* control) {
  auto& c = static_cast<ControllerControlSpace::ControlType*>(control)->recipe;
  c.choice = std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
  c.seed = rng_();
}

}  // namespace dcgplan::planning::ompl_adapter

#pragma once
// The planning problem as OMPL's control framework sees it (docs/planner.md, "OMPL's planners"):
//   state    (mode, q, q̇, t, cube pose) — a whole control::State, with the controller that reached it;
//   control  a recipe for one of our controllers: which kind (a random target in the state's mode
//            or a transition to one of its neighbouring modes) and the seed of its random target.
//            The propagator turns it into a control::Controller once it sees the state (OMPL's
//            SST samples controls without a state), and simulates that controller to its end: one
//            OMPL propagation step is one whole controller.
//   distance joint positions (rad) + kObjectWeight × cube position (m) + kModePenalty when the
//            modes differ.
//   projection (KPIECE, EST, PDST): the cube's position and the mode.

#include <cstdint>
#include <random>

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/ControlSpace.h>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/system.hpp"

namespace dcgplan::planning::ompl_adapter {

// The box the cube's position is sampled in and projected from: the surfaces' tops and the goal
// region, and above the highest of them by half the box's horizontal diagonal.
struct ObjectBounds {
  Eigen::Vector3d lower, upper;
  static ObjectBounds of(const control::System& system);
};

class ControllerStateSpace : public ompl::base::StateSpace {
 public:
  static constexpr double kObjectWeight = 5.0;  // rad of joint motion per metre of cube motion
  static constexpr double kModePenalty = 1.0;   // added when two states are in different modes

  class StateType : public ompl::base::State {
   public:
    control::State state;
    control::Controller reached_by;  // the controller whose simulation ended here (none at the start)
    bool valid = true;               // false: the controller ended without a usable state
  };

  ControllerStateSpace(const control::System& system, std::uint64_t seed);

  unsigned int getDimension() const override;
  double getMaximumExtent() const override;
  double getMeasure() const override { return 1.0; }
  void enforceBounds(ompl::base::State*) const override {}
  bool satisfiesBounds(const ompl::base::State*) const override { return true; }
  void copyState(ompl::base::State* destination, const ompl::base::State* source) const override;
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  bool equalStates(const ompl::base::State* a, const ompl::base::State* b) const override;
  // Controllers connect states, straight lines do not: `from` up to the middle, then `to`.
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;
  ompl::base::State* allocState() const override;  // joints sized, at zero
  void freeState(ompl::base::State* state) const override { delete static_cast<StateType*>(state); }
  void registerProjections() override;

  const control::System& system() const { return system_; }
  const ObjectBounds& objectBounds() const { return bounds_; }
  std::uint64_t nextSeed() const { return seed_ * 0x9E3779B97F4A7C15ull + ++samplers_made_; }

 private:
  const control::System& system_;
  ObjectBounds bounds_;
  std::uint64_t seed_;
  mutable std::uint64_t samplers_made_ = 0;
};

// States for the planners' exploration (RRT's and SST's random states, EST's and PDST's samples
// near a state): a uniform mode, joints uniform within the limits, the cube uniform in its box.
class ControllerStateSampler : public ompl::base::StateSampler {
 public:
  explicit ControllerStateSampler(const ControllerStateSpace* space);
  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean, double std_dev) override;

 private:
  const control::System& system_;
  ObjectBounds bounds_;
  std::mt19937_64 rng_;
};

class CubeAndModeProjection : public ompl::base::ProjectionEvaluator {
 public:
  explicit CubeAndModeProjection(const ControllerStateSpace* space);
  unsigned int getDimension() const override { return 4; }
  void project(const ompl::base::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override;
  void defaultCellSizes() override;
};

class ControllerControlSpace : public ompl::control::ControlSpace {
 public:
  struct Recipe {
    double choice = 0.0;     // in [0, 1): random target or the k-th neighbouring mode, equally likely
    std::uint64_t seed = 0;  // of the random target
    bool operator==(const Recipe&) const = default;
  };
  class ControlType : public ompl::control::Control {
   public:
    Recipe recipe;
  };

  explicit ControllerControlSpace(const std::shared_ptr<ControllerStateSpace>& space, std::uint64_t seed);
  unsigned int getDimension() const override { return 2; }
  ompl::control::Control* allocControl() const override { return new ControlType(); }
  void freeControl(ompl::control::Control* control) const override { delete static_cast<ControlType*>(control); }
  void copyControl(ompl::control::Control* destination, const ompl::control::Control* source) const override;
  bool equalControls(const ompl::control::Control* a, const ompl::control::Control* b) const override;
  void nullControl(ompl::control::Control* control) const override;
  ompl::control::ControlSamplerPtr allocDefaultControlSampler() const override;

 private:
  std::uint64_t seed_;
  mutable std::uint64_t samplers_made_ = 0;
};

class ControllerControlSampler : public ompl::control::ControlSampler {
 public:
  ControllerControlSampler(const ompl::control::ControlSpace* space, std::uint64_t seed)
      : ControlSampler(space), rng_(seed) {}
  using ompl::control::ControlSampler::sample;
  void sample(ompl::control::Control* control) override;

 private:
  std::mt19937_64 rng_;
};

}  // namespace dcgplan::planning::ompl_adapter

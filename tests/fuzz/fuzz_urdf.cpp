// Fuzz target: URDF text -> KinematicModel::fromUrdfString; a model that builds is then put
// through forward kinematics, velocities, bias accelerations and Jacobians of every link (what
// `dcgplan robot --q` and the planner do with it).
#include <algorithm>
#include <cmath>
#include <string>

#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"
#include "fuzz_support.hpp"

namespace {
// Relative mesh paths resolve against our arm's folder, as for scenarios/robots/*.urdf.
const std::string kBaseDir = std::string(DCGPLAN_SOURCE_DIR) + "/scenarios/robots";
const std::string kName = "fuzz-input.urdf";

void exercise(const dcgplan::kinematics::KinematicModel& model) {
  using namespace dcgplan::kinematics;
  KinematicData data(model);
  const int nq = model.nq();
  Eigen::VectorXd q(nq), qd(nq);
  for (int i = 0; i < nq; ++i) {
    const double lo = model.positionLower()[i], hi = model.positionUpper()[i];
    q[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.3;
    qd[i] = 0.1 * (i + 1);
  }
  forwardKinematics(model, data, q, qd);
  Matrix6Xd J(6, nq);
  const Eigen::Vector3d point(0.01, -0.02, 0.03);
  for (int link = 0; link < model.numLinks(); ++link) {
    pointJacobian(model, data, link, point, PointFrame::kLink, J);
    (void)pointVelocity(model, data, link, point, PointFrame::kLink);
    (void)pointBiasAcceleration(model, data, link, point, PointFrame::kWorld);
    for (int other = 0; other < model.numLinks(); other += std::max(1, model.numLinks() / 8))
      (void)model.adjacent(link, other);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dcgplan;
  const std::string_view xml = fuzz::text(data, size);
  fuzz::expectOnlyInputErrors(
      [&] {
        const auto model = kinematics::KinematicModel::fromUrdfString(xml, kBaseDir, {}, kName);
        exercise(model);
      },
      [&](const Diagnostic& d) {
        if (d.file.empty()) fuzz::finding("diagnostic without a file: " + d.format());
      });
  return 0;
}

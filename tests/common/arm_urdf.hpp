#pragma once
// The arm of the benchmarks (iiwa 14 with a parallel gripper), as the repository holds it.
#include <string>

namespace dcgplan::test {

inline const std::string kArmUrdf = std::string(DCGPLAN_SOURCE_DIR) + "/scenarios/robots/iiwa14_gripper.urdf";

}  // namespace dcgplan::test

#pragma once
// A robot's kinematic model rebuilt from what a result file stores of it.

#include <filesystem>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::verify {

inline kinematics::KinematicModel storedModel(const RobotWorldData& rw) {
  kinematics::ModelOptions mo;
  for (const std::string& p : rw.package_paths) mo.package_paths.emplace_back(p);
  for (std::size_t i = 0; i < rw.locked_joints.size(); ++i) {
    if (static_cast<Eigen::Index>(i) < rw.locked_values.size())
      mo.locked_joints[rw.locked_joints[i]] = rw.locked_values[static_cast<Eigen::Index>(i)];
  }
  const std::filesystem::path urdf_path(rw.urdf_path);
  return kinematics::KinematicModel::fromUrdfString(
      rw.urdf, urdf_path.parent_path(), mo, rw.urdf_path.empty() ? "/world/robots/" + rw.name + "/urdf" : rw.urdf_path);
}

}  // namespace dcgplan::verify

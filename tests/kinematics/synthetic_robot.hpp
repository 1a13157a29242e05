#pragma once
// A small synthetic URDF exercising every supported joint type: continuous, prismatic along a
// skew axis, revolute about a skew axis, fixed, two mimic joints (prismatic and revolute) and a
// second branch from the root. Sibling joints appear in the file out of name order on purpose.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include "temp_dir.hpp"

namespace dcgplan::kinematics::test {

inline std::string syntheticUrdf(const std::string& camera_collision = "") {
  return R"(<?xml version="1.0"?>
<robot name="synthetic">
  <link name="base">
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.3 0.1"/></geometry></collision>
  </link>
  <joint name="z_camera_mount" type="fixed">
    <parent link="base"/><child link="camera"/><origin xyz="0.3 0 0.5" rpy="0 0.5 3.0"/>
  </joint>
  <link name="camera">)" +
         camera_collision + R"(</link>
  <joint name="a_turn" type="continuous">
    <parent link="base"/><child link="turntable"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="turntable">
    <collision name="ball"><origin xyz="0.01 0.02 0.03" rpy="0.3 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
  </link>
  <joint name="b_lift" type="prismatic">
    <parent link="turntable"/><child link="carriage"/><origin xyz="0.1 0 0.2" rpy="0 0.3 0"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.2" upper="0.3" velocity="0.5" effort="100"/>
  </joint>
  <link name="carriage"/>
  <joint name="c_elbow" type="revolute">
    <parent link="carriage"/><child link="forearm"/><origin xyz="0 0.1 0.3" rpy="0.4 -0.2 0.1"/>
    <axis xyz="0.3 -1 0.2"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="20"/>
  </joint>
  <link name="forearm"/>
  <joint name="g_wrist_follower" type="revolute">
    <parent link="forearm"/><child link="follower"/><origin xyz="0.05 0 0.1" rpy="0 0 0.2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/>
    <mimic joint="c_elbow" multiplier="0.5" offset="-0.1"/>
  </joint>
  <link name="follower"/>
  <joint name="d_hand_mount" type="fixed">
    <parent link="forearm"/><child link="hand"/><origin xyz="0 0 0.25" rpy="0 0 0.5"/>
  </joint>
  <link name="hand"/>
  <joint name="f_finger_b" type="prismatic">
    <parent link="hand"/><child link="finger_b"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1" velocity="0.2" effort="10"/>
    <mimic joint="e_finger_a" multiplier="-2" offset="0.01"/>
  </joint>
  <link name="finger_b"/>
  <joint name="e_finger_a" type="prismatic">
    <parent link="hand"/><child link="finger_a"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.2" effort="10"/>
  </joint>
  <link name="finger_a"/>
</robot>
)";
}

// Sets an environment variable for the scope, restoring the previous value afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace dcgplan::kinematics::test

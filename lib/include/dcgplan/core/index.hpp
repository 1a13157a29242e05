#pragma once
// Element access with the signed indices this code uses (int, Eigen::Index) for robots, links,
// modes, nodes and samples: the one place that converts such an index for a standard container,
// so that call sites read as what they mean.
//
//   const Pose& tool = at(kinematics, robot).linkPose(tool_link);

#include <concepts>
#include <cstddef>
#include <type_traits>

namespace dcgplan {

template <class Index>
concept IndexLike = std::integral<Index> || std::is_enum_v<Index>;  // an enum indexes a table of its values

template <class Container, IndexLike Index>
constexpr decltype(auto) at(Container&& container, Index index) {
  return container[static_cast<std::size_t>(index)];
}

}  // namespace dcgplan

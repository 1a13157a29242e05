// `dcgplan robot URDF`: inspect a robot description (joint tree, limits, collision geometry, FK).
#include "command.hpp"

namespace dcgplan::app {

void addRobotCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("robot", "Inspect a URDF: joints, limits, collision geometry, FK");
  cmd->callback([&action] { action = [] { return int{kExitFailed}; }; });
}

}  // namespace dcgplan::app

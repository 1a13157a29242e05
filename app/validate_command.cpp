// `dcgplan validate FILE...`: schema and semantic checks of scenario files, no planning.
#include <iostream>

#include "command.hpp"
#include "dcgplan/control/controller.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace dcgplan::app {

void addValidateCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("validate", "Check scenario files (schema and semantics) without planning");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("files", *files, "Scenario files (YAML)")->required();
  cmd->callback([&action, files] {
    action = [files] {
      int status = kExitOk;
      for (const std::string& file : *files) {
        const int result = runReportingInputErrors([&] {
          const Scenario scenario = loadScenario(file);
          // The checks of the planning system (grasps, start state, reach), for each object alone.
          int modes = 0;
          for (int k = 0; k < scenario.numObjects(); ++k) {
            const Scenario one = scenario.withOnlyObject(k);
            const control::System system(one);
            if (const std::optional<Diagnostic> problem = control::startStateDiagnostic(system))
              throw InputError(*problem);
            if (std::vector<Diagnostic> problems = control::reachDiagnostics(system); !problems.empty())
              throw InputError(std::move(problems));
            modes = system.graph().numModes();
          }
          std::cout << file << ": valid (scenario '" << scenario.name << "': " << scenario.robots.size() << " robots, "
                    << scenario.surfaces.size() << " surfaces, " << scenario.obstacles.size() << " obstacles, ";
          if (scenario.numObjects() == 1)
            std::cout << modes << " modes)\n";
          else
            std::cout << scenario.numObjects() << " objects of " << modes << " modes each)\n";
          return int{kExitOk};
        });
        if (result != kExitOk) status = result;
      }
      return status;
    };
  });
}

}  // namespace dcgplan::app

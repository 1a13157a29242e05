// `dcgplan modes SCENARIO [--dot]`: the scenario's mode graph as a table or as Graphviz DOT.
#include <iomanip>
#include <iostream>

#include "command.hpp"
#include "dcgplan/modes/mode_product.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace dcgplan::app {

namespace {

// Several objects: each has the graph printed below; the scenario's modes are their product under
// the gripper rule, counted rather than listed.
void printObjects(const Scenario& scenario) {
  std::vector<ModeProduct::Object> objects;
  std::string names;
  for (int k = 0; k < scenario.numObjects(); ++k) {
    const Scenario one = scenario.withOnlyObject(k);
    objects.push_back({one.object.name, buildModeGraph(one)});
    names += (k ? ", " : "") + one.object.name;
  }
  const ModeProduct product(std::move(objects));
  std::cout << scenario.name << ": " << scenario.numObjects() << " objects (" << names
            << "), each with the modes below; a mode of the scenario is one mode per object with at most one object "
               "per gripper ("
            << product.count() << " modes), and a switch moves one object along an edge of its graph\n";
}

void printTable(const Scenario& scenario, const ModeGraph& graph) {
  if (scenario.numObjects() > 1) printObjects(scenario);
  std::cout << (scenario.numObjects() > 1 ? "each object" : scenario.name) << ": " << graph.numModes() << " modes, "
            << graph.numEdges() << " edges\n";
  std::size_t width = 4;
  for (const Mode& mode : graph.modes()) width = std::max(width, mode.name.size());
  std::cout << std::left << std::setw(4) << "#" << std::setw(static_cast<int>(width) + 2) << "mode" << std::setw(9)
            << "kind" << std::setw(6) << "face"
            << "neighbours\n";
  const std::shared_ptr<const ObjectShape> object = makeObjectShape(scenario.object);
  for (int i = 0; i < graph.numModes(); ++i) {
    const Mode& mode = graph.mode(i);
    std::cout << std::setw(4) << i << std::setw(static_cast<int>(width) + 2) << mode.name << std::setw(9)
              << (graph.isGrasp(i) ? "grasp" : "placed") << std::setw(6) << object->faceName(mode.face);
    for (int neighbour : graph.neighbours(i)) std::cout << neighbour << ' ';
    std::cout << '\n';
  }
}

}  // namespace

void addModesCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("modes", "Print the scenario's mode graph (modes and edges)");
  struct Options {
    std::string file;
    bool dot = false;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("scenario", options->file, "Scenario file (YAML)")->required();
  cmd->add_flag("--dot", options->dot,
                "Print the graph in Graphviz DOT format (with several objects: the graph of each)");
  cmd->callback([&action, options] {
    action = [options] {
      return runReportingInputErrors([&] {
        const Scenario scenario = loadScenario(options->file);
        const ModeGraph graph = buildModeGraph(scenario);
        if (options->dot)
          std::cout << graph.toDot(scenario.name);
        else
          printTable(scenario, graph);
        return int{kExitOk};
      });
    };
  });
}

}  // namespace dcgplan::app

// `dcgplan simulate RESULT.h5`: the plan replayed in MuJoCo as a physics check (docs/simulate.md).
// Exit 0 when the cube ends in the goal and no check fails, 1 otherwise, 2 for bad input.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/simulate/simulate.hpp"
#include "option_checks.hpp"

namespace dcgplan::app {

namespace {

struct SimulateOptions {
  std::string file;
  std::string out;
  std::string mjcf;
  bool json = false;
  simulate::Options options;
};

int simulateCommand(const SimulateOptions& o) {
  simulate::Options options = o.options;
  options.record = !o.out.empty();
  options.command_line = commandLine();
  std::unique_ptr<simulate::Simulation> simulation;
  try {
    simulation = std::make_unique<simulate::Simulation>(readResultFile(o.file), options);
  } catch (const InputError& e) {
    // The simulation's own refusals name no file: they are about this one.
    std::vector<Diagnostic> diagnostics = e.diagnostics();
    for (Diagnostic& d : diagnostics)
      if (d.file.empty()) d.file = o.file;
    throw InputError(std::move(diagnostics));
  }
  if (!o.out.empty()) checkResultFileWritable(o.out);  // fail before the simulation, not after
  if (!o.mjcf.empty()) {
    std::ofstream(o.mjcf) << simulation->mjcf();
  }
  const simulate::Report report = simulation->run();
  if (report.trajectory) {
    try {
      writeResultFile(o.out, *report.trajectory);
    } catch (const ResultWriteError& e) {
      spdlog::error("{}", e.what());
      return kExitFailed;
    }
  }
  if (o.json)
    std::cout << simulate::reportJson(report) << "\n";
  else
    std::cout << simulate::reportText(report, o.file);
  return report.ok() ? kExitOk : kExitFailed;
}

}  // namespace

void addSimulateCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Replay a plan in a physics engine (MuJoCo): torques, tracking, contacts, where the cube ends");
  auto o = std::make_shared<SimulateOptions>();
  cmd->add_option("result", o->file, "Result file (HDF5) with a plan, written by dcgplan run")->required();
  cmd->add_flag("--json", o->json, "Print the report as one JSON object");
  cmd->add_option("-o,--out", o->out, "Write the simulated trajectory as a result file (for dcgplan view)");
  cmd->add_option("--settle", o->options.settle, "Seconds the world runs on after the plan's end")
      ->check(nonNegativeNumber("of seconds"))
      ->capture_default_str();
  cmd->add_option("--timestep", o->options.timestep, "MuJoCo's time step, s (the controller runs every step)")
      ->check(numberFromTo(1e-5, 0.01, "a time step in seconds"))
      ->capture_default_str();
  cmd->add_option("--mjcf", o->mjcf, "Also write the generated MuJoCo model (MJCF) to this file");
  cmd->callback(
      [&action, o] { action = [o] { return runReportingInputErrors([&] { return simulateCommand(*o); }); }; });
}

}  // namespace dcgplan::app

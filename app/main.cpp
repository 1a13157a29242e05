// dcgplan: the command-line front end. Each subcommand lives in its own *_command.cpp file.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "command.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/core/version.hpp"
#include "option_checks.hpp"

namespace dcgplan::app {

namespace {
std::string g_command_line;
}  // namespace

const std::string& commandLine() { return g_command_line; }

int runReportingInputErrors(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    for (const Diagnostic& d : e.diagnostics()) std::cerr << d.format() << "\n";
    return kExitBadInput;
  }
}

}  // namespace dcgplan::app

int main(int argc, char** argv) {
  using namespace dcgplan::app;
  spdlog::set_default_logger(spdlog::stderr_color_mt("dcgplan"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"dcgplan: planning manipulation in dynamic environments with constraint-based controllers", "dcgplan"};
  app.formatter(std::make_shared<HelpFormatter>());
  app.set_version_flag("--version", std::string("dcgplan ") + dcgplan::kVersion + " (" + dcgplan::kCommit + ")");
  app.require_subcommand(1);
  app.fallthrough();  // --log-level is accepted after the subcommand too
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "Log verbosity: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  for (int i = 0; i < argc; ++i) g_command_line += (i ? " " : "") + std::string(argv[i]);
  CommandAction action;
  addRunCommand(app, action);
  addValidateCommand(app, action);
  addModesCommand(app, action);
  addRobotCommand(app, action);
  addInfoCommand(app, action);
  addVerifyCommand(app, action);
  addViewCommand(app, action);
  addExportCommand(app, action);
  addExecuteCommand(app, action);
  addSimulateCommand(app, action);
  // Unknown options are collected, not refused by CLI11, so that the message can say which option
  // was meant (a subcommand's fall through to the top, --log-level being accepted after it).
  app.allow_extras();
  for (CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) command->allow_extras();

  if (const std::string unknown = unknownCommandMessage(app, argc, argv); !unknown.empty()) {
    std::cerr << unknown << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and the hint to --help
    return kExitBadInput;
  }
  if (const std::vector<std::string> extras = app.remaining(true); !extras.empty()) {
    const std::string unknown = unknownOptionMessage(app, extras);
    const std::string command = app.get_subcommands().empty() ? "" : " " + app.get_subcommands().front()->get_name();
    std::cerr << (unknown.empty() ? "dcgplan" + command + ": unexpected argument '" + extras.front() + "'; see --help"
                                  : unknown)
              << "\n";
    return kExitBadInput;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  if (!action) return kExitBadInput;
  try {
    return action();
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return kExitFailed;
  }
}

// `dcgplan execute RESULT.h5`: run a plan in worlds that differ from its scenario (docs/execution.md)
// and print how often it succeeds. Exit 0 when it ran (whatever the success rate), 1 when no trial
// could be drawn, 2 for bad input.
#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/execute/execute.hpp"
#include "dcgplan/io/result_file.hpp"
#include "option_checks.hpp"

namespace dcgplan::app {

namespace {

struct ExecuteOptions {
  std::string file;
  std::vector<std::string> perturb;  // NAME=SIZE
  std::string mode = "closed-loop";
  std::string out_dir;
  bool json = false;
  execute::Options options;
};

std::string trialFileName(int index) { return fmt::format("trial-{:03}.h5", index); }

void printTable(const std::string& file, const execute::Summary& s, const execute::Options& o) {
  std::printf("%s: %s, %d trials, perturb %s%s\n", file.c_str(), execute::modeName(o.mode), s.trials,
              execute::perturbationText(o.perturbation).c_str(), o.replan ? ", replanning" : "");
  std::printf("  succeeded   %d of %d (%.1f %%)\n", s.succeeded, s.trials, 100.0 * s.success_rate);
  std::string failures;
  for (const auto& [cause, count] : s.failures)
    failures += (failures.empty() ? "" : ", ") + cause + " " + std::to_string(count);
  std::printf("  failures    %s\n", failures.empty() ? "none" : failures.c_str());
  std::printf("  redraws     %d (start states refused and drawn again)\n", s.redraws);
  if (o.replan) std::printf("  replans     %d in %d trials\n", s.replans, s.trials_replanned);
  if (std::isnan(s.execution_time_median_s))
    std::printf("  execution   no trial succeeded\n");
  else
    std::printf("  execution   median %.2f s, max %.2f s (succeeded trials)\n", s.execution_time_median_s,
                s.execution_time_max_s);
  std::printf("  took        %.2f s\n", s.seconds);
}

int executeCommand(const ExecuteOptions& o) {
  execute::Options options = o.options;
  for (const std::string& assignment : o.perturb) execute::setPerturbation(assignment, options.perturbation);
  options.mode = o.mode == "open-loop" ? execute::Mode::kOpenLoop : execute::Mode::kClosedLoop;
  options.plan_file = std::filesystem::absolute(o.file).string();
  options.command_line = commandLine();
  const std::filesystem::path out_dir = o.out_dir;
  options.keep_results = !o.out_dir.empty();
  const execute::Execution execution(readResultFile(o.file), options);
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    checkResultFileWritable(out_dir / trialFileName(0));  // fail before the trials, not after
  }
  bool written = true;
  const execute::Report report = execution.run([&](const execute::Trial& trial) {
    if (!trial.result) return;
    try {
      writeResultFile(out_dir / trialFileName(trial.index), *trial.result);
    } catch (const ResultWriteError& e) {
      spdlog::error("{}", e.what());
      written = false;
    }
  });
  if (o.json)
    std::cout << execute::summaryJson(report.summary, options) << "\n";
  else
    printTable(o.file, report.summary, options);
  if (!written) return kExitFailed;
  const auto undrawn = report.summary.failures.find("no_valid_draw");
  if (undrawn != report.summary.failures.end() && undrawn->second == report.summary.trials) {
    spdlog::error("no trial could be drawn: every draw gave an invalid start state (smaller perturbations?)");
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

void addExecuteCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd =
      app.add_subcommand("execute", "Run a plan in worlds that differ from its scenario; report how often it succeeds");
  auto o = std::make_shared<ExecuteOptions>();
  cmd->add_option("result", o->file, "Result file (HDF5) with a plan, written by dcgplan run")->required();
  cmd->add_option("--trials", o->options.trials, "Trials, each with its own draw of the differences")
      ->check(wholeNumberAtLeast(1, "of trials"))
      ->capture_default_str();
  cmd->add_option("--seed", o->options.seed, "Seed of the draws (trial i draws from its own stream of it)")
      ->check(wholeNumberAtLeast(0, "as seed"))
      ->capture_default_str();
  cmd->add_option("--perturb", o->perturb,
                  "NAME=SIZE, may be given several times: cube_position=R (m, a disc), cube_yaw=A (rad), belt_speed=F "
                  "(speed factor in [1-F, 1+F]), start_q=A (rad per joint), sensing=S (m, Gaussian per axis and step)");
  cmd->add_option(
         "--mode", o->mode,
         "closed-loop (the plan's controllers from the true state) or open-loop (the joint trajectory replayed)")
      ->check(CLI::IsMember({"closed-loop", "open-loop"}))
      ->capture_default_str();
  cmd->add_flag("--replan", o->options.replan,
                "Closed loop: when a controller fails, brake, plan again from the true state, go on (at most 5 times)");
  cmd->add_option("--replan-time-limit", o->options.replan_time_limit,
                  "Time limit of each replan, s (the world moves on that long)")
      ->check(positiveNumber("of seconds"))
      ->capture_default_str();
  cmd->add_option("--threads", o->options.threads, "Trials run in parallel (default: one per core)")
      ->check(wholeNumberAtLeast(1, "of threads"));
  cmd->add_option("--out-dir", o->out_dir,
                  "Write each trial's result file as DIR/trial-NNN.h5 (its /world is the true world)");
  cmd->add_flag("--json", o->json, "Print the summary as one JSON object");
  cmd->callback([&action, o] { action = [o] { return runReportingInputErrors([&] { return executeCommand(*o); }); }; });
}

}  // namespace dcgplan::app

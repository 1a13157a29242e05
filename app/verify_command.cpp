// `dcgplan verify OUT.h5`: independent re-check of the stored trajectory against the stored world
// (docs/result-format.md). Exit 0 when every check passes, 1 on any violation, 2 for a bad file.
// `--independent` checks with the second verifier (dcgplan::crosscheck: KDL, FCL, no planner code).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "dcgplan/crosscheck/crosscheck.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/verify/verify.hpp"

namespace dcgplan::app {

namespace {

// Either verifier's report: the pairs never checked (when asked), the report, the exit code.
template <class Report, class Options, class Format>
int printReport(const Report& report, const Options& options, Format&& format) {
  if (options.exclusions) {
    std::cout << "excluded pairs (" << report.excluded_pairs.size() << "):\n";
    for (const auto& p : report.excluded_pairs) std::cout << "  " << p.a << " | " << p.b << ": " << p.reason << "\n";
  }
  std::cout << format(report, options.max_per_kind);
  return int{report.ok() ? kExitOk : kExitFailed};
}

}  // namespace

void addVerifyCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("verify", "Re-check a result's trajectory: limits, collisions, contacts, goal");
  struct Options {
    std::string file;
    std::size_t max_per_kind = 5;
    bool exclusions = false;
    bool independent = false;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("result", options->file, "Result file (HDF5) written by dcgplan run")->required();
  cmd->add_option("--max-per-kind", options->max_per_kind, "Violation runs printed per kind (all are counted)")
      ->capture_default_str();
  cmd->add_flag("--list-exclusions", options->exclusions,
                "Also list the body pairs never checked (rigid, adjacent, touching at the start)");
  cmd->add_flag("--independent", options->independent,
                "Check with the second verifier, which shares no code with the planner but the result file's reader: "
                "KDL's kinematics and dynamics of the stored URDF, FCL's distances (meshes as convex hulls), the same "
                "checks and tolerances (docs/result-format.md)");
  cmd->callback([&action, options] {
    action = [options] {
      return runReportingInputErrors([&] {
        const ResultFile result = readResultFile(options->file);
        std::cout << options->file << ": " << result.info.scenario_name << " (status " << result.result.status << ")\n";
        if (options->independent)
          return printReport(crosscheck::crosscheckResult(result), *options, crosscheck::formatReport);
        return printReport(verify::verifyResult(result), *options, verify::formatReport);
      });
    };
  });
}

}  // namespace dcgplan::app

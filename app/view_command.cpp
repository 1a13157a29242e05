// `dcgplan view RESULT.h5 | SCENARIO.yaml [-o PAGE.html] [--verify]`: the plan (or a scenario's
// start state) as one self-contained HTML page with a 3-D animation (docs/viewer.md).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <memory>

#include "command.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"
#include "dcgplan/view/page.hpp"
#include "dcgplan/view/products.hpp"
#include "option_checks.hpp"

namespace dcgplan::app {

namespace {

struct ViewOptions {
  std::string input;
  std::string output;
  bool verify = false;
  double frame_rate = view::SceneOptions{}.frame_rate;
  std::string title;
};

bool isHdf5File(const std::string& path) {
  static constexpr char kSignature[] = "\x89HDF\r\n\x1a\n";
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  return in.read(head, sizeof head) && std::equal(head, head + 8, kSignature);
}

int view(const ViewOptions& o) {
  const bool is_result = isHdf5File(o.input);
  const ResultFile result = is_result ? readResultFile(o.input) : view::startStateResult(loadScenario(o.input));
  const bool no_trajectory = result.trajectory.size() == 0;
  if (no_trajectory && is_result)  // a run without a solution: its world at the start
    spdlog::warn(
        "{} holds no trajectory (status {}): the page shows the start state{}", o.input, result.result.status,
        result.closest ? " and the " + std::to_string(result.closest->mode.size()) + " nodes nearest the goal" : "");
  view::PageOptions page;
  page.title = o.title;
  if (o.verify && is_result && !no_trajectory) {
    const verify::Report report = verify::verifyResult(result);
    page.verdict = verify::verdictLine(report);
    page.verdict_ok = report.ok();
  }
  std::string html;
  try {
    html = view::resultPage(result, page, o.frame_rate);
  } catch (const view::MissingDependency& e) {
    spdlog::error("{}", e.what());
    return kExitFailed;
  }
  const std::string output = o.output.empty() ? std::filesystem::path(o.input).stem().string() + ".html" : o.output;
  try {
    view::writeFileAtomically(output, html);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return kExitFailed;
  }
  spdlog::info("{:.1f} MB -> {}", static_cast<double>(html.size()) / 1e6, output);
  return kExitOk;
}

}  // namespace

void addViewCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand(
      "view", "Write a self-contained HTML page with a 3-D animation of a plan (or a scenario's start)");
  auto options = std::make_shared<ViewOptions>();
  cmd->add_option("file", options->input,
                  "Result file (HDF5) of dcgplan run, or a scenario (YAML) to see its start state")
      ->required();
  cmd->add_option("-o,--output", options->output,
                  "The page to write (default: <file name>.html in the current folder)");
  cmd->add_flag("--verify", options->verify, "Run the checks of dcgplan verify and show their verdict on the page");
  cmd->add_option("--frame-rate", options->frame_rate, "Poses stored per second of trajectory time")
      ->check(numberFromTo(1.0, 1000.0, "a number of poses per second"))
      ->capture_default_str();
  cmd->add_option("--title", options->title, "Page title (default: the scenario's name)");
  cmd->callback(
      [&action, options] { action = [options] { return runReportingInputErrors([&] { return view(*options); }); }; });
}

}  // namespace dcgplan::app

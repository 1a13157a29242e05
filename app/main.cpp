#include <CLI/CLI.hpp>

#include "dcgplan/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dcgplan: planning manipulation in dynamic environments"};
  app.set_version_flag("--version", std::string("dcgplan ") + dcgplan::kVersion);
  CLI11_PARSE(app, argc, argv);
  return 0;
}

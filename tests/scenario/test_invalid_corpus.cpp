// Every file in tests/data/invalid/ must be refused with exactly the diagnostics of its
// .expected file ("LINE:COLUMN: key: message", one per line; {DIR} stands for the folder and
// {ROOT} for the source tree).
#include <catch2/catch.hpp>
#include <fstream>

#include "dcgplan/core/error.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string substitute(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST_CASE("each invalid scenario is refused with its exact line, column and message") {
  const fs::path root = DCGPLAN_SOURCE_DIR;
  const fs::path folder = root / "tests" / "data" / "invalid";
  int cases = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    ++cases;
    const fs::path relative = fs::relative(entry.path(), root);
    fs::path expected_file = entry.path();
    expected_file.replace_extension(".expected");
    INFO(relative.string());
    REQUIRE(fs::exists(expected_file));
    std::string expected = readFile(expected_file);
    expected = substitute(substitute(expected, "{DIR}", folder.string()), "{ROOT}", root.string());

    std::string actual;
    try {
      dcgplan::loadScenario(entry.path());
      FAIL("accepted an invalid scenario");
    } catch (const dcgplan::InputError& e) {
      for (const dcgplan::Diagnostic& d : e.diagnostics()) {
        CHECK(d.file == entry.path().string());
        dcgplan::Diagnostic without_file = d;
        without_file.file.clear();
        // Without a file name, format() leaves out the position too: put it back.
        actual += std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + without_file.format() + "\n";
      }
    }
    CHECK(actual == expected);
  }
  CHECK(cases >= 20);
}

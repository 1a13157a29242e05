// Bad result files (docs/reliability.md): empty, random, truncated, damaged, HDF5 of another
// kind, parts missing or of the wrong type or shape. The reader refuses each with an InputError
// naming the file (and the object, where there is one), and `dcgplan info` and `dcgplan verify`
// exit 2 with that message: no crash, no other exception.
#include <H5Cpp.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <functional>
#include <random>

#include "dcgplan/core/error.hpp"
#include "run_program.hpp"
#include "synthetic_result.hpp"
#include "temp_dir.hpp"

using namespace dcgplan;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

// The message of the InputError readResultFile throws; a test failure for anything else.
std::string refusal(const fs::path& p) {
  try {
    readResultFile(p);
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics().front().file == p.string());
    return e.diagnostics().front().format();
  }
  FAIL("read without an error: " << p);
  return {};
}

// info and verify: exit 2, the reader's message first on stderr, nothing on stdout.
void commandsRefuse(const fs::path& p, const std::string& message) {
  for (const char* command : {"info", "verify"}) {
    INFO(command << " " << p);
    const testing::ProgramRun run = testing::runDcgplan({command, p.string()});
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, StartsWith(message));
    CHECK(run.out.empty());
  }
}

// A clean result: benchmark 1 with a trajectory that verifies.
const ResultFile& clean() {
  static const ResultFile r = testing::benchmark1Clean().result;
  return r;
}

// A copy of the clean result changed by `edit` with the HDF5 C++ API.
fs::path tampered(const TempDir& dir, const std::string& name, const std::function<void(H5::H5File&)>& edit) {
  const fs::path p = dir.path() / (name + ".h5");
  writeResultFile(p, clean());
  H5::H5File f(p.string(), H5F_ACC_RDWR);
  edit(f);
  return p;
}

void replaceWithStrings(H5::H5File& f, const std::string& path) {
  f.unlink(path);
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t n = 3;
  const char* values[] = {"a", "b", "c"};
  f.createDataSet(path, t, H5::DataSpace(1, &n)).write(values, t);
}

void replaceWithDoubles(H5::H5File& f, const std::string& path, std::vector<hsize_t> dims) {
  f.unlink(path);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  const std::vector<double> values(count, 0.5);
  f.createDataSet(path, H5::PredType::IEEE_F64LE, H5::DataSpace(static_cast<int>(dims.size()), dims.data()))
      .write(values.data(), H5::PredType::NATIVE_DOUBLE);
}

void replaceAttrWithInt(H5::H5File& f, const std::string& object, const std::string& name) {
  H5::Group g = f.openGroup(object);
  g.removeAttr(name);
  const int v = 7;
  g.createAttribute(name, H5::PredType::STD_I32LE, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_INT, &v);
}

}  // namespace

TEST_CASE("bad bytes: empty, random, the signature alone, truncated anywhere", "[io][bad-files]") {
  TempDir dir{"dcgplan-test-bad"};
  writeBytes(dir.path() / "empty.h5", "");
  CHECK_THAT(refusal(dir.path() / "empty.h5"), Contains("not an HDF5 file"));
  commandsRefuse(dir.path() / "empty.h5", (dir.path() / "empty.h5").string() + ": not an HDF5 file");

  std::mt19937 random(11);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(random() & 0xff);
  writeBytes(dir.path() / "random.h5", noise);
  CHECK_THAT(refusal(dir.path() / "random.h5"), Contains("not an HDF5 file"));

  // The HDF5 signature followed by noise.
  writeBytes(dir.path() / "signature.h5", std::string("\x89HDF\r\n\x1a\n", 8) + noise);
  const std::string signature = refusal(dir.path() / "signature.h5");
  CHECK_THAT(signature, Contains("truncated or damaged"));
  commandsRefuse(dir.path() / "signature.h5", signature);

  // Cut off anywhere: at the signature, in the superblock, in the metadata, in the data.
  writeResultFile(dir.path() / "whole.h5", clean());
  const std::string whole = readBytes(dir.path() / "whole.h5");
  int cuts = 0;
  for (std::size_t length : {std::size_t{4}, std::size_t{8}, std::size_t{64}, std::size_t{512}, std::size_t{2048},
                             whole.size() / 4, whole.size() / 2, whole.size() - 4096, whole.size() - 1}) {
    INFO("truncated to " << length << " of " << whole.size() << " bytes");
    const fs::path p = dir.path() / ("cut-" + std::to_string(length) + ".h5");
    writeBytes(p, whole.substr(0, length));
    const std::string message = refusal(p);
    CHECK((message.find("not an HDF5 file") != std::string::npos ||
           message.find("truncated or damaged") != std::string::npos));
    ++cuts;
  }
  CHECK(cuts == 9);
  commandsRefuse(dir.path() / ("cut-" + std::to_string(whole.size() / 2) + ".h5"),
                 refusal(dir.path() / ("cut-" + std::to_string(whole.size() / 2) + ".h5")));
  // Not here: bytes flipped inside the file's metadata. HDF5 1.10 itself then reads out of
  // bounds (its global heap, see docs/reliability.md); what our reader does with damaged content
  // is fuzzed through the HDF5 API instead (tests/fuzz/fuzz_result.cpp).
}

TEST_CASE("HDF5 files of another kind", "[io][bad-files]") {
  TempDir dir{"dcgplan-test-bad"};
  {
    // What a user's own h5py script might write: datasets, no dcgplan attributes.
    H5::H5File f((dir.path() / "data.h5").string(), H5F_ACC_TRUNC);
    const hsize_t n = 10;
    const std::vector<double> v(n, 1.0);
    f.createDataSet("/trajectory", H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n))
        .write(v.data(), H5::PredType::NATIVE_DOUBLE);
  }
  const std::string data = refusal(dir.path() / "data.h5");
  CHECK_THAT(data, Contains("not a dcgplan result file (no root attribute 'format')"));
  commandsRefuse(dir.path() / "data.h5", data);

  const fs::path int_format = tampered(dir, "int-format", [](H5::H5File& f) { replaceAttrWithInt(f, "/", "format"); });
  CHECK_THAT(refusal(int_format), Contains("attribute 'format'"));
  commandsRefuse(int_format, refusal(int_format));

  const fs::path no_version =
      tampered(dir, "no-version", [](H5::H5File& f) { f.openGroup("/").removeAttr("format_version"); });
  CHECK_THAT(refusal(no_version), Contains("format_version"));
}

TEST_CASE("missing, mistyped and misshapen parts are named", "[io][bad-files]") {
  TempDir dir{"dcgplan-test-bad"};
  struct Case {
    std::string name, object;
    std::function<void(H5::H5File&)> edit;
  };
  const std::vector<Case> cases = {
      {"no-world", "/world", [](H5::H5File& f) { f.unlink("/world"); }},
      {"no-robots", "/world/robots", [](H5::H5File& f) { f.unlink("/world/robots"); }},
      {"no-trajectory", "/trajectory", [](H5::H5File& f) { f.unlink("/trajectory"); }},
      {"no-scenario", "/scenario", [](H5::H5File& f) { f.unlink("/scenario"); }},
      {"no-modes-face", "/modes/face", [](H5::H5File& f) { f.unlink("/modes/face"); }},
      {"no-status", "status", [](H5::H5File& f) { f.openGroup("/result").removeAttr("status"); }},
      {"q-strings", "/trajectory/q", [](H5::H5File& f) { replaceWithStrings(f, "/trajectory/q"); }},
      {"t-2d", "/trajectory/t",
       [](H5::H5File& f) {
         replaceWithDoubles(f, "/trajectory/t", {4, 2});
       }},
      {"q-columns", "/trajectory/q",
       [](H5::H5File& f) {
         replaceWithDoubles(f, "/trajectory/q", {5, 3});
       }},
      {"q-rows", "/trajectory/q",
       [](H5::H5File& f) {
         const hsize_t rows = 3;
         const auto J = static_cast<hsize_t>(clean().trajectory.joint_names.size());
         replaceWithDoubles(f, "/trajectory/q", {rows, J});
       }},
      {"mode-strings", "/trajectory/mode", [](H5::H5File& f) { replaceWithStrings(f, "/trajectory/mode"); }},
      {"status-int", "status", [](H5::H5File& f) { replaceAttrWithInt(f, "/result", "status"); }},
      {"names-int", "names", [](H5::H5File& f) { replaceAttrWithInt(f, "/world/robots", "names"); }},
      {"pose-short", "base_pose",
       [](H5::H5File& f) {
         H5::Group g = f.openGroup("/world/robots/A");
         g.removeAttr("base_pose");
         const hsize_t n = 3;
         const double v[3] = {0, 0, 0};
         g.createAttribute("base_pose", H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n))
             .write(H5::PredType::NATIVE_DOUBLE, v);
       }},
      {"adjacency-strings", "/modes/adjacency", [](H5::H5File& f) { replaceWithStrings(f, "/modes/adjacency"); }},
      {"progress-length", "/progress", [](H5::H5File& f) { replaceWithDoubles(f, "/progress/t_wall", {7}); }},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path p = tampered(dir, c.name, c.edit);
    const std::string message = refusal(p);
    CHECK_THAT(message, StartsWith(p.string() + ": "));
    CHECK_THAT(message, Contains(c.object));
    commandsRefuse(p, message);
  }
}

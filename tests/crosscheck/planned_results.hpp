#pragma once
// Real result files for the crosscheck tests: a scenario planned with one thread and a seed (the
// same plan on every machine), written once per test process, and helpers that edit a copy of it
// with the HDF5 C++ API as a tamperer would.
#include <H5Cpp.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dcgplan/io/result_file.hpp"
#include "dcgplan/run/run.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "temp_dir.hpp"

namespace dcgplan::testing {

inline const TempDir& resultFolder() {
  static const TempDir folder("dcgplan-test-crosscheck");
  return folder;
}

// The result of planning `scenario` (a path under the source folder) with one thread and `seed`.
inline std::filesystem::path plannedResult(const std::string& scenario, std::uint64_t seed = 1) {
  static std::map<std::string, std::filesystem::path> planned;
  const std::string key = scenario + "#" + std::to_string(seed);
  if (const auto it = planned.find(key); it != planned.end()) return it->second;
  setenv("ROS_PACKAGE_PATH", DCGPLAN_ROBOTS_DIR, 1);  // the Panda's meshes
  run::RunChoices choices;
  choices.seed = seed;
  choices.threads = 1;
  choices.time_limit = 600.0;  // ends only a search gone wrong: one thread and a seed make one plan
  const run::Run prepared(loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / scenario), choices);
  const run::RunOutcome outcome = prepared.solve({}, "test_crosscheck");
  if (outcome.result.result.status != "solved") throw std::runtime_error(scenario + " was not solved");
  const std::filesystem::path file =
      resultFolder().path() / (std::filesystem::path(scenario).stem().string() + "-s" + std::to_string(seed) + ".h5");
  writeResultFile(file, outcome.result);
  planned[key] = file;
  return file;
}

// A copy of `original` named `name`, changed by `edit`.
inline std::filesystem::path tamperedCopy(const std::filesystem::path& original, const std::string& name,
                                          const std::function<void(H5::H5File&)>& edit) {
  const std::filesystem::path copy = resultFolder().path() / (name + ".h5");
  std::filesystem::copy_file(original, copy, std::filesystem::copy_options::overwrite_existing);
  H5::H5File file(copy.string(), H5F_ACC_RDWR);
  edit(file);
  return copy;
}

// A dataset of doubles (row-major) read whole and written back.
struct DoubleDataset {
  std::vector<double> values;
  std::vector<hsize_t> dims;
  double& at(hsize_t row, hsize_t col) { return values[row * dims.at(1) + col]; }
};

inline DoubleDataset readDoubles(H5::H5File& file, const std::string& path) {
  H5::DataSet set = file.openDataSet(path);
  DoubleDataset d;
  H5::DataSpace space = set.getSpace();
  d.dims.resize(static_cast<std::size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(d.dims.data());
  hsize_t n = 1;
  for (hsize_t dim : d.dims) n *= dim;
  d.values.resize(n);
  set.read(d.values.data(), H5::PredType::NATIVE_DOUBLE);
  return d;
}

inline void writeDoubles(H5::H5File& file, const std::string& path, const DoubleDataset& d) {
  file.openDataSet(path).write(d.values.data(), H5::PredType::NATIVE_DOUBLE);
}

inline std::vector<double> readDoublesAttribute(H5::H5File& file, const std::string& group, const std::string& name) {
  H5::Attribute attribute = file.openGroup(group).openAttribute(name);
  std::vector<double> values(static_cast<std::size_t>(attribute.getSpace().getSimpleExtentNpoints()));
  attribute.read(H5::PredType::NATIVE_DOUBLE, values.data());
  return values;
}

inline void writeDoublesAttribute(H5::H5File& file, const std::string& group, const std::string& name,
                                  const std::vector<double>& values) {
  file.openGroup(group).openAttribute(name).write(H5::PredType::NATIVE_DOUBLE, values.data());
}

// Replaces a string attribute's value (the result file's strings have variable length).
inline void writeStringAttribute(H5::H5File& file, const std::string& group, const std::string& name,
                                 const std::string& value) {
  H5::Attribute attribute = file.openGroup(group).openAttribute(name);
  attribute.write(attribute.getStrType(), value);
}

}  // namespace dcgplan::testing

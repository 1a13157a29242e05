// Fuzz target: a valid result file, damaged through the HDF5 API as the input says, then read by
// readResultFile and (when it reads) checked by verify::verifyResult and by the independent
// crosscheck::crosscheckResult, as `dcgplan info`, `dcgplan verify` and `dcgplan verify
// --independent` do. The input is a list of edits, not the file's bytes: bytes flipped in HDF5's
// own metadata make HDF5 1.10 itself read out of bounds (docs/reliability.md), which no reader
// built on it can prevent; what is ours is how the reader and the verifier treat damaged content.
//
// Each edit is an opcode byte and its operands; objects and attributes are chosen by index among
// those of the file (groups and datasets in name order):
//   0 unlink an object          4 add an attribute (a name the reader looks for) of any type
//   1 replace it by a dataset   5 overwrite a dataset's values with input bytes
//     of any type and shape     6 replace a dataset by one of its type with other dimensions
//   2 remove an attribute       7 overwrite an attribute's values with input bytes
//   3 replace an attribute by one of any type and shape
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "dcgplan/crosscheck/crosscheck.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"
#include "fuzz_support.hpp"

namespace {
namespace fs = std::filesystem;
using namespace dcgplan;

// The one-arm test scenario: five samples at rest, one random controller, a three-node tree,
// outcomes, progress and a mesh obstacle, so that every part of the layout is there to damage.
ResultFile sample() {
  const Scenario scenario = loadScenario(std::string(DCGPLAN_SOURCE_DIR) + "/tests/data/scenarios/one_arm.yaml");
  ResultFile r = makeResultSkeleton(scenario, buildModeGraph(scenario));
  const Eigen::Index J = static_cast<Eigen::Index>(r.trajectory.joint_names.size());
  const int N = 5;
  Eigen::VectorXd start(J);
  Eigen::Index c = 0;
  for (const RobotWorldData& robot : r.world.robots) {
    start.segment(c, robot.start.size()) = robot.start;
    c += robot.start.size();
  }
  r.info.seed = 1;
  r.result.status = "solved";
  r.result.execution_time_s = 0.04;
  r.result.outcome_names = {"converged", "collision"};
  r.result.outcome_counts = {2, 1};
  r.result.mode_pair_from = {0};
  r.result.mode_pair_to = {0};
  r.result.mode_pair_outcomes.setConstant(1, 2, 1);
  TrajectoryData& tr = r.trajectory;
  tr.t = Eigen::VectorXd::LinSpaced(N, 0.0, 0.04);
  tr.q = start.transpose().replicate(N, 1);
  tr.qd.setZero(N, J);
  tr.u.setZero(N, J);
  tr.object_pose = r.world.object_start_pose.transpose().replicate(N, 1);
  tr.object_twist.setZero(N, 6);
  tr.mode.assign(N, 0);
  r.plan.kind = {"random"};
  r.plan.from_mode = {0};
  r.plan.to_mode = {0};
  r.plan.t_start = Eigen::VectorXd::Constant(1, 0.0);
  r.plan.t_end = Eigen::VectorXd::Constant(1, 0.04);
  r.plan.target_q = start.transpose();
  TreeData tree;
  tree.parent = {-1, 0, 0};
  tree.mode = {0, 0, 0};
  tree.t = Eigen::VectorXd::LinSpaced(3, 0.0, 0.04);
  tree.q = start.transpose().replicate(3, 1);
  tree.object_pose = r.world.object_start_pose.transpose().replicate(3, 1);
  r.tree = tree;
  r.progress = {{0.5, 1.0}, {3, 9}, {NAN, 0.04}};
  ObstacleWorldData mesh;
  mesh.name = "tetra";
  mesh.shape = "mesh";
  mesh.pose << 2.0, 2.0, 0.1, 1.0, 0.0, 0.0, 0.0;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1;
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  r.world.obstacles.push_back(mesh);
  return r;
}

// The input, consumed front to back; zeros once it is used up.
struct Input {
  const std::uint8_t* data;
  std::size_t size;
  bool empty() const { return size == 0; }
  std::uint8_t byte() {
    if (size == 0) return 0;
    --size;
    return *data++;
  }
  std::vector<std::uint8_t> bytes(std::size_t n) {
    std::vector<std::uint8_t> out(n, 0);
    const std::size_t k = std::min(n, size);
    std::copy_n(data, k, out.begin());
    data += k;
    size -= k;
    return out;
  }
};

struct Base {
  fs::path file = fs::temp_directory_path() / ("dcgplan-fuzz-result-" + std::to_string(::getpid()) + ".h5");
  std::string bytes;
  std::vector<std::string> objects;  // every group and dataset but the root, in name order
  Base() {
    writeResultFile(file, sample());
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, &Base::visit, &objects, H5O_INFO_BASIC);
    H5Fclose(f);
  }
  ~Base() {
    std::error_code ec;
    fs::remove(file, ec);
  }
  static herr_t visit(hid_t, const char* name, const H5O_info_t*, void* out) {
    if (std::strcmp(name, ".") != 0) static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
    return 0;
  }
};

// A type from the input: the numeric types the writer uses and others, strings of both kinds.
hid_t anyType(Input& in) {
  switch (in.byte() % 8) {
    case 0: return H5Tcopy(H5T_IEEE_F64LE);
    case 1: return H5Tcopy(H5T_STD_I32LE);
    case 2: return H5Tcopy(H5T_STD_I64LE);
    case 3: return H5Tcopy(H5T_STD_U8LE);
    case 4: return H5Tcopy(H5T_IEEE_F32BE);
    case 5: {
      const hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, H5T_VARIABLE);
      H5Tset_cset(t, H5T_CSET_UTF8);
      return t;
    }
    case 6: {
      const hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, 1 + in.byte() % 12);
      return t;
    }
    default: return H5Tcopy(H5T_STD_U64LE);
  }
}

// A dataspace from the input: scalar, or up to 3 dimensions of up to 9 elements each.
hid_t anySpace(Input& in) {
  const int rank = in.byte() % 4;
  if (rank == 0) return H5Screate(H5S_SCALAR);
  hsize_t dims[3];
  for (int i = 0; i < rank; ++i) dims[i] = in.byte() % 10;
  return H5Screate_simple(rank, dims, nullptr);
}

// Writes values for an object of `type` and `space` from the input through `write` (variable-length
// strings as short strings of input bytes).
template <class Write>
void writeValues(Input& in, hid_t type, hid_t space, Write&& write) {
  const hssize_t n = std::max<hssize_t>(H5Sget_select_npoints(space), 0);
  if (H5Tis_variable_str(type) > 0) {
    std::vector<std::string> strings(static_cast<std::size_t>(n));
    std::vector<const char*> pointers;
    for (std::string& s : strings) {
      const std::vector<std::uint8_t> b = in.bytes(in.byte() % 16);
      s.assign(b.begin(), b.end());
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      pointers.push_back(s.c_str());
    }
    write(type, pointers.empty() ? nullptr : static_cast<const void*>(pointers.data()));
    return;
  }
  // Numbers in the file's own type, bytes straight from the input (NaN, huge, negative, ...).
  const std::vector<std::uint8_t> values = in.bytes(static_cast<std::size_t>(n) * H5Tget_size(type));
  write(type, values.data());
}

// Replaces the object at `path` by a dataset of `type` and `space` filled from the input.
void recreateDataset(hid_t file, const std::string& path, hid_t type, hid_t space, Input& in) {
  H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  const hid_t ds = H5Dcreate2(file, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) return;
  writeValues(in, type, space, [&](hid_t t, const void* v) { H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v); });
  H5Dclose(ds);
}

void edit(hid_t file, const std::vector<std::string>& objects, Input& in) {
  const std::string& path = objects[in.byte() % objects.size()];
  const int op = in.byte() % 8;
  switch (op) {
    case 0: H5Ldelete(file, path.c_str(), H5P_DEFAULT); return;
    case 1: {
      const hid_t type = anyType(in), space = anySpace(in);
      recreateDataset(file, path, type, space, in);
      H5Sclose(space);
      H5Tclose(type);
      return;
    }
    default: break;
  }
  const hid_t obj = H5Oopen(file, path.c_str(), H5P_DEFAULT);
  if (obj < 0) return;
  H5O_info_t info;
  H5Oget_info2(obj, &info, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS);
  auto attrName = [&](hsize_t index) {
    char name[256] = "";
    H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, index, name, sizeof name, H5P_DEFAULT);
    return std::string(name);
  };
  const bool has_attrs = info.num_attrs > 0;
  if ((op == 2 || op == 3 || op == 7) && !has_attrs) {
    H5Oclose(obj);
    return;
  }
  const std::string attr = has_attrs ? attrName(in.byte() % info.num_attrs) : std::string();
  switch (op) {
    case 2: H5Adelete(obj, attr.c_str()); break;
    case 3:
    case 4: {
      static const char* const kNames[] = {"format",      "format_version", "names",   "columns",   "status",
                                           "joint_names", "seed",           "threads", "base_pose", "size",
                                           "shape",       "start",          "extent"};
      const std::string name = op == 3 ? attr : kNames[in.byte() % std::size(kNames)];
      if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
      const hid_t type = anyType(in), space = anySpace(in);
      const hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) {
        writeValues(in, type, space, [&](hid_t t, const void* v) { H5Awrite(a, t, v); });
        H5Aclose(a);
      }
      H5Sclose(space);
      H5Tclose(type);
      break;
    }
    case 5:
    case 6:
      if (info.type == H5O_TYPE_DATASET) {
        const hid_t type = H5Dget_type(obj);
        hid_t space = H5Dget_space(obj);
        if (op == 6) {
          H5Sclose(space);
          space = anySpace(in);
          H5Oclose(obj);
          recreateDataset(file, path, type, space, in);
          H5Sclose(space);
          H5Tclose(type);
          return;
        }
        writeValues(in, type, space,
                    [&](hid_t t, const void* v) { H5Dwrite(obj, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v); });
        H5Sclose(space);
        H5Tclose(type);
      }
      break;
    case 7: {
      const hid_t a = H5Aopen(obj, attr.c_str(), H5P_DEFAULT);
      if (a >= 0) {
        const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
        writeValues(in, type, space, [&](hid_t t, const void* v) { H5Awrite(a, t, v); });
        H5Sclose(space);
        H5Tclose(type);
        H5Aclose(a);
      }
      break;
    }
    default: break;
  }
  H5Oclose(obj);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Base base;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failed edits are simply skipped
  {
    std::ofstream out(base.file, std::ios::binary | std::ios::trunc);
    out.write(base.bytes.data(), static_cast<std::streamsize>(base.bytes.size()));
    if (!out) fuzz::finding("cannot write the temporary file " + base.file.string());
  }
  Input in{data, size};
  const hid_t file = H5Fopen(base.file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) fuzz::finding("cannot open the sample result file");
  for (int edits = 0; edits < 8 && !in.empty(); ++edits) edit(file, base.objects, in);
  H5Fclose(file);

  std::optional<ResultFile> result;
  fuzz::expectOnlyInputErrors([&] { result = readResultFile(base.file); },
                              [&](const Diagnostic& d) {
                                if (d.file != base.file.string())
                                  fuzz::finding("diagnostic does not name the file: " + d.format());
                              });
  if (!result) return 0;
  // The verifier refuses stored URDF text it cannot rebuild with an InputError naming the robot.
  fuzz::expectOnlyInputErrors([&] { (void)verify::formatReport(verify::verifyResult(*result)); },
                              [](const Diagnostic&) {});
  fuzz::expectOnlyInputErrors([&] { (void)crosscheck::formatReport(crosscheck::crosscheckResult(*result)); },
                              [](const Diagnostic&) {});
  return 0;
}

#include "hdf5_util.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace dcgplan::io::h5 {

namespace {

using RowMajorD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

H5::DataSpace scalarSpace() { return H5::DataSpace(H5S_SCALAR); }

H5::DataSpace space1(std::size_t n) {
  const hsize_t dims[1] = {static_cast<hsize_t>(n)};
  return H5::DataSpace(1, dims);
}

H5::DataSpace space2(std::size_t rows, std::size_t cols) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  return H5::DataSpace(2, dims);
}

std::vector<const char*> cStrings(const std::vector<std::string>& values) {
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  return ptrs;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw ReadError(where + ": " + what); }

// Dimensions of a simple dataspace (empty for a scalar one).
std::vector<hsize_t> dimsOf(const H5::DataSpace& space) {
  const int rank = space.getSimpleExtentNdims();
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) space.getSimpleExtentDims(dims.data());
  return dims;
}

std::string attrWhere(const H5::H5Object& obj, const std::string& name) {
  return pathOf(obj) + " attribute '" + name + "'";
}
std::string dsWhere(const H5::Group& group, const std::string& name) {
  std::string base = pathOf(group);
  if (base.empty() || base.back() != '/') base += '/';
  return base + name;
}

H5::Attribute openAttr(const H5::H5Object& obj, const std::string& name) {
  if (!obj.attrExists(name)) fail(attrWhere(obj, name), "missing");
  return obj.openAttribute(name);
}

H5::DataSet openDs(const H5::Group& group, const std::string& name) {
  if (!group.nameExists(name)) fail(dsWhere(group, name), "missing dataset");
  return group.openDataSet(name);
}

// Strings of an attribute or dataset (any rank), variable or fixed length.
template <class Object>
std::vector<std::string> readStringElements(const Object& obj, const std::string& where) {
  if (obj.getTypeClass() != H5T_STRING) fail(where, "is not a string");
  const H5::StrType type = obj.getStrType();
  const H5::DataSpace space = obj.getSpace();
  const hssize_t n = space.getSimpleExtentNpoints();
  std::vector<std::string> out;
  if (n <= 0) return out;
  out.reserve(static_cast<std::size_t>(n));
  if (type.isVariableStr()) {
    std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
    obj.read(type, buf.data());
    for (char* p : buf) out.emplace_back(p != nullptr ? p : "");
    H5Dvlen_reclaim(type.getId(), space.getId(), H5P_DEFAULT, buf.data());
  } else {
    const std::size_t size = type.getSize();
    std::vector<char> buf(size * static_cast<std::size_t>(n));
    obj.read(type, buf.data());
    for (hssize_t i = 0; i < n; ++i) {
      const char* p = buf.data() + static_cast<std::size_t>(i) * size;
      out.emplace_back(p, strnlen(p, size));
    }
  }
  return out;
}

template <class Object>
void checkNumeric(const Object& obj, const std::string& where) {
  const H5T_class_t c = obj.getTypeClass();
  if (c != H5T_INTEGER && c != H5T_FLOAT) fail(where, "is not numeric");
}

template <class Object, class T>
std::vector<T> readNumericElements(const Object& obj, const H5::PredType& mem, const std::string& where) {
  checkNumeric(obj, where);
  const hssize_t n = obj.getSpace().getSimpleExtentNpoints();
  std::vector<T> out(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (!out.empty()) obj.read(out.data(), mem);
  return out;
}

// DataSet::read(buf, type) and Attribute::read(type, buf) differ in argument order.
struct AttrReader {
  const H5::Attribute& a;
  H5T_class_t getTypeClass() const { return a.getTypeClass(); }
  H5::StrType getStrType() const { return a.getStrType(); }
  H5::DataSpace getSpace() const { return a.getSpace(); }
  void read(const H5::DataType& t, void* buf) const { a.read(t, buf); }
  void read(void* buf, const H5::DataType& t) const { a.read(t, buf); }
};
struct DsReader {
  const H5::DataSet& d;
  H5T_class_t getTypeClass() const { return d.getTypeClass(); }
  H5::StrType getStrType() const { return d.getStrType(); }
  H5::DataSpace getSpace() const { return d.getSpace(); }
  void read(const H5::DataType& t, void* buf) const { d.read(buf, t); }
  void read(void* buf, const H5::DataType& t) const { d.read(buf, t); }
};

template <class T>
std::vector<T> readDataset1D(const H5::Group& group, const std::string& name, const H5::PredType& mem) {
  const std::string where = dsWhere(group, name);
  const H5::DataSet ds = openDs(group, name);
  if (dimsOf(ds.getSpace()).size() != 1) fail(where, "must be 1-D");
  return readNumericElements<DsReader, T>(DsReader{ds}, mem, where);
}

template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> readDataset2D(const H5::Group& group, const std::string& name,
                                                                    const H5::PredType& mem, long columns) {
  const std::string where = dsWhere(group, name);
  const H5::DataSet ds = openDs(group, name);
  const std::vector<hsize_t> dims = dimsOf(ds.getSpace());
  if (dims.size() != 2) fail(where, "must be 2-D");
  if (columns >= 0 && dims[1] != static_cast<hsize_t>(columns))
    fail(where, "has " + std::to_string(dims[1]) + " columns, expected " + std::to_string(columns));
  const std::vector<Scalar> flat = readNumericElements<DsReader, Scalar>(DsReader{ds}, mem, where);
  using RowMajor = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto rows = static_cast<Eigen::Index>(dims[0]);
  const auto cols = static_cast<Eigen::Index>(dims[1]);
  if (rows == 0 || cols == 0) return Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>(rows, cols);
  return Eigen::Map<const RowMajor>(flat.data(), rows, cols);
}

template <class T>
void writeNumericAttr(H5::H5Object& obj, const std::string& name, const H5::PredType& file_type,
                      const H5::PredType& mem_type, const T* values, std::size_t n, bool scalar) {
  H5::Attribute a = obj.createAttribute(name, file_type, scalar ? scalarSpace() : space1(n));
  if (scalar || n > 0) a.write(mem_type, values);
}

template <class T>
void writeNumeric1D(H5::Group& group, const std::string& name, const H5::PredType& file_type,
                    const H5::PredType& mem_type, const T* values, std::size_t n) {
  H5::DataSet ds = group.createDataSet(name, file_type, space1(n));
  if (n > 0) ds.write(values, mem_type);
}

void writeColumns(H5::DataSet& ds, const std::vector<std::string>& columns) {
  H5::H5Object& obj = ds;
  writeAttr(obj, "columns", columns);
}

template <class Scalar>
void writeNumeric2D(H5::Group& group, const std::string& name, const H5::PredType& file_type,
                    const H5::PredType& mem_type, const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& m,
                    const std::vector<std::string>& columns) {
  const std::size_t rows = static_cast<std::size_t>(m.rows());
  const std::size_t cols = columns.size();
  if (rows > 0 && static_cast<std::size_t>(m.cols()) != cols) {
    throw std::invalid_argument(name + ": " + std::to_string(m.cols()) + " columns but " + std::to_string(cols) +
                                " column names");
  }
  H5::DataSet ds = group.createDataSet(name, file_type, space2(rows, cols));
  if (rows > 0 && cols > 0) {
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
    ds.write(row_major.data(), mem_type);
  }
  writeColumns(ds, columns);
}

}  // namespace

H5::StrType utf8String() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

H5::Group createOrderedGroup(H5::Group& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  if (gcpl < 0) throw H5::GroupIException("createOrderedGroup", "H5Pcreate failed");
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  const hid_t id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("createOrderedGroup", "H5Gcreate2 failed for " + name);
  H5::Group group(id);  // takes its own reference
  H5Gclose(id);
  return group;
}

std::vector<std::string> memberNames(const H5::Group& group) {
  std::vector<std::string> names;
  auto callback = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  H5E_BEGIN_TRY {
    if (H5Literate(group.getId(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, callback, &names) < 0) {
      names.clear();
      index = 0;
      H5Literate(group.getId(), H5_INDEX_NAME, H5_ITER_INC, &index, callback, &names);
    }
  }
  H5E_END_TRY;
  return names;
}

void writeAttr(H5::H5Object& obj, const std::string& name, const std::string& value) {
  const H5::StrType type = utf8String();
  H5::Attribute a = obj.createAttribute(name, type, scalarSpace());
  a.write(type, value);
}

void writeAttr(H5::H5Object& obj, const std::string& name, const char* value) {
  writeAttr(obj, name, std::string(value));
}

void writeAttr(H5::H5Object& obj, const std::string& name, const std::vector<std::string>& values) {
  const H5::StrType type = utf8String();
  H5::Attribute a = obj.createAttribute(name, type, space1(values.size()));
  if (!values.empty()) {
    const std::vector<const char*> ptrs = cStrings(values);
    a.write(type, ptrs.data());
  }
}

void writeAttr(H5::H5Object& obj, const std::string& name, double value) {
  writeNumericAttr(obj, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, &value, 1, true);
}
void writeAttr(H5::H5Object& obj, const std::string& name, std::int32_t value) {
  writeNumericAttr(obj, name, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, &value, 1, true);
}
void writeAttr(H5::H5Object& obj, const std::string& name, std::int64_t value) {
  writeNumericAttr(obj, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, &value, 1, true);
}
void writeAttr(H5::H5Object& obj, const std::string& name, std::uint64_t value) {
  writeNumericAttr(obj, name, H5::PredType::STD_U64LE, H5::PredType::NATIVE_UINT64, &value, 1, true);
}
void writeAttr(H5::H5Object& obj, const std::string& name, const Eigen::VectorXd& values) {
  writeNumericAttr(obj, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, values.data(),
                   static_cast<std::size_t>(values.size()), false);
}

void writeString(H5::Group& group, const std::string& name, const std::string& value) {
  const H5::StrType type = utf8String();
  H5::DataSet ds = group.createDataSet(name, type, scalarSpace());
  ds.write(value, type);
}

void writeStrings(H5::Group& group, const std::string& name, const std::vector<std::string>& values) {
  const H5::StrType type = utf8String();
  H5::DataSet ds = group.createDataSet(name, type, space1(values.size()));
  if (!values.empty()) {
    const std::vector<const char*> ptrs = cStrings(values);
    ds.write(ptrs.data(), type);
  }
}

void writeVector(H5::Group& group, const std::string& name, const std::vector<double>& values) {
  writeNumeric1D(group, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, values.data(), values.size());
}
void writeVector(H5::Group& group, const std::string& name, const Eigen::VectorXd& values) {
  writeNumeric1D(group, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, values.data(),
                 static_cast<std::size_t>(values.size()));
}
void writeVector(H5::Group& group, const std::string& name, const std::vector<std::int32_t>& values) {
  writeNumeric1D(group, name, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, values.data(), values.size());
}
void writeVector(H5::Group& group, const std::string& name, const std::vector<std::int64_t>& values) {
  writeNumeric1D(group, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, values.data(), values.size());
}

void writeMatrix(H5::Group& group, const std::string& name, const Eigen::MatrixXd& m,
                 const std::vector<std::string>& columns) {
  writeNumeric2D<double>(group, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, m, columns);
}
void writeMatrix(H5::Group& group, const std::string& name,
                 const Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic>& m,
                 const std::vector<std::string>& columns) {
  writeNumeric2D<std::int32_t>(group, name, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, m, columns);
}
void writeMatrix(H5::Group& group, const std::string& name,
                 const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>& m,
                 const std::vector<std::string>& columns) {
  writeNumeric2D<std::uint8_t>(group, name, H5::PredType::STD_U8LE, H5::PredType::NATIVE_UINT8, m, columns);
}

bool hasAttr(const H5::H5Object& obj, const std::string& name) { return obj.attrExists(name); }

std::string readStringAttr(const H5::H5Object& obj, const std::string& name) {
  const std::string where = attrWhere(obj, name);
  const H5::Attribute a = openAttr(obj, name);
  if (!dimsOf(a.getSpace()).empty()) fail(where, "must be a single string");
  std::vector<std::string> v = readStringElements(AttrReader{a}, where);
  if (v.size() != 1) fail(where, "must be a single string");
  return v.front();
}

std::vector<std::string> readStringsAttr(const H5::H5Object& obj, const std::string& name) {
  const std::string where = attrWhere(obj, name);
  const H5::Attribute a = openAttr(obj, name);
  if (dimsOf(a.getSpace()).size() > 1) fail(where, "must be a 1-D list of strings");
  return readStringElements(AttrReader{a}, where);
}

namespace {
template <class T>
T readScalarAttr(const H5::H5Object& obj, const std::string& name, const H5::PredType& mem) {
  const std::string where = attrWhere(obj, name);
  const H5::Attribute a = openAttr(obj, name);
  const std::vector<T> v = readNumericElements<AttrReader, T>(AttrReader{a}, mem, where);
  if (v.size() != 1) fail(where, "must be a single number");
  return v.front();
}
}  // namespace

double readDoubleAttr(const H5::H5Object& obj, const std::string& name) {
  return readScalarAttr<double>(obj, name, H5::PredType::NATIVE_DOUBLE);
}
std::int64_t readInt64Attr(const H5::H5Object& obj, const std::string& name) {
  return readScalarAttr<std::int64_t>(obj, name, H5::PredType::NATIVE_INT64);
}
std::uint64_t readUint64Attr(const H5::H5Object& obj, const std::string& name) {
  return readScalarAttr<std::uint64_t>(obj, name, H5::PredType::NATIVE_UINT64);
}

Eigen::VectorXd readDoublesAttr(const H5::H5Object& obj, const std::string& name, long expected) {
  const std::string where = attrWhere(obj, name);
  const H5::Attribute a = openAttr(obj, name);
  if (dimsOf(a.getSpace()).size() > 1) fail(where, "must be 1-D");
  const std::vector<double> v =
      readNumericElements<AttrReader, double>(AttrReader{a}, H5::PredType::NATIVE_DOUBLE, where);
  if (expected >= 0 && v.size() != static_cast<std::size_t>(expected))
    fail(where, "has " + std::to_string(v.size()) + " values, expected " + std::to_string(expected));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::string readString(const H5::Group& group, const std::string& name) {
  const std::string where = dsWhere(group, name);
  const H5::DataSet ds = openDs(group, name);
  std::vector<std::string> v = readStringElements(DsReader{ds}, where);
  if (v.size() != 1) fail(where, "must be a single string");
  return v.front();
}

std::vector<std::string> readStrings(const H5::Group& group, const std::string& name) {
  const std::string where = dsWhere(group, name);
  const H5::DataSet ds = openDs(group, name);
  if (dimsOf(ds.getSpace()).size() != 1) fail(where, "must be a 1-D list of strings");
  return readStringElements(DsReader{ds}, where);
}

std::vector<double> readDoubles(const H5::Group& group, const std::string& name) {
  return readDataset1D<double>(group, name, H5::PredType::NATIVE_DOUBLE);
}
Eigen::VectorXd readVector(const H5::Group& group, const std::string& name) {
  const std::vector<double> v = readDoubles(group, name);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
std::vector<std::int32_t> readInt32s(const H5::Group& group, const std::string& name) {
  return readDataset1D<std::int32_t>(group, name, H5::PredType::NATIVE_INT32);
}
std::vector<std::int64_t> readInt64s(const H5::Group& group, const std::string& name) {
  return readDataset1D<std::int64_t>(group, name, H5::PredType::NATIVE_INT64);
}

Eigen::MatrixXd readMatrix(const H5::Group& group, const std::string& name, long columns) {
  return readDataset2D<double>(group, name, H5::PredType::NATIVE_DOUBLE, columns);
}
Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic> readMatrixInt32(const H5::Group& group,
                                                                            const std::string& name, long columns) {
  return readDataset2D<std::int32_t>(group, name, H5::PredType::NATIVE_INT32, columns);
}
Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> readMatrixUint8(const H5::Group& group,
                                                                            const std::string& name, long columns) {
  return readDataset2D<std::uint8_t>(group, name, H5::PredType::NATIVE_UINT8, columns);
}

std::string pathOf(const H5::H5Object& obj) {
  try {
    return obj.getObjName();
  } catch (const H5::Exception&) {
    return "?";
  }
}

}  // namespace dcgplan::io::h5

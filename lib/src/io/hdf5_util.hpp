#pragma once
// Small helpers on the HDF5 C++ API for the result file: variable-length UTF-8 strings, string
// lists, numeric attributes, 1-D datasets and 2-D datasets with their `columns` attribute.
// Readers throw ReadError (turned into InputError by the caller) naming the object.

#include <H5Cpp.h>

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace dcgplan::io::h5 {

struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

H5::StrType utf8String();

// Groups whose members are listed in creation order (HDF5 link creation-order index).
H5::Group createOrderedGroup(H5::Group& parent, const std::string& name);
// Member names of a group: creation order when tracked, name order otherwise.
std::vector<std::string> memberNames(const H5::Group& group);

// --- writing
void writeAttr(H5::H5Object& obj, const std::string& name, const std::string& value);
void writeAttr(H5::H5Object& obj, const std::string& name, const char* value);
void writeAttr(H5::H5Object& obj, const std::string& name, const std::vector<std::string>& values);
void writeAttr(H5::H5Object& obj, const std::string& name, double value);
void writeAttr(H5::H5Object& obj, const std::string& name, std::int32_t value);
void writeAttr(H5::H5Object& obj, const std::string& name, std::int64_t value);
void writeAttr(H5::H5Object& obj, const std::string& name, std::uint64_t value);
void writeAttr(H5::H5Object& obj, const std::string& name, const Eigen::VectorXd& values);

void writeString(H5::Group& group, const std::string& name, const std::string& value);
void writeStrings(H5::Group& group, const std::string& name, const std::vector<std::string>& values);
void writeVector(H5::Group& group, const std::string& name, const std::vector<double>& values);
void writeVector(H5::Group& group, const std::string& name, const Eigen::VectorXd& values);
void writeVector(H5::Group& group, const std::string& name, const std::vector<std::int32_t>& values);
void writeVector(H5::Group& group, const std::string& name, const std::vector<std::int64_t>& values);
// rows x columns.size(); `m` may be 0 x anything when rows == 0.
void writeMatrix(H5::Group& group, const std::string& name, const Eigen::MatrixXd& m,
                 const std::vector<std::string>& columns);
void writeMatrix(H5::Group& group, const std::string& name,
                 const Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic>& m,
                 const std::vector<std::string>& columns);
void writeMatrix(H5::Group& group, const std::string& name,
                 const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>& m,
                 const std::vector<std::string>& columns);

// --- reading (ReadError on a missing object, wrong type class or wrong shape)
bool hasAttr(const H5::H5Object& obj, const std::string& name);
std::string readStringAttr(const H5::H5Object& obj, const std::string& name);
std::vector<std::string> readStringsAttr(const H5::H5Object& obj, const std::string& name);
double readDoubleAttr(const H5::H5Object& obj, const std::string& name);
std::int64_t readInt64Attr(const H5::H5Object& obj, const std::string& name);
std::uint64_t readUint64Attr(const H5::H5Object& obj, const std::string& name);
// A 1-D numeric attribute; `expected` >= 0 checks its length.
Eigen::VectorXd readDoublesAttr(const H5::H5Object& obj, const std::string& name, long expected = -1);

std::string readString(const H5::Group& group, const std::string& name);
std::vector<std::string> readStrings(const H5::Group& group, const std::string& name);
std::vector<double> readDoubles(const H5::Group& group, const std::string& name);
Eigen::VectorXd readVector(const H5::Group& group, const std::string& name);
std::vector<std::int32_t> readInt32s(const H5::Group& group, const std::string& name);
std::vector<std::int64_t> readInt64s(const H5::Group& group, const std::string& name);
// A 2-D dataset; `columns` >= 0 checks the number of columns.
Eigen::MatrixXd readMatrix(const H5::Group& group, const std::string& name, long columns = -1);
Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic> readMatrixInt32(const H5::Group& group,
                                                                            const std::string& name, long columns = -1);
Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> readMatrixUint8(const H5::Group& group,
                                                                            const std::string& name, long columns = -1);

// Full HDF5 path of an object, for messages.
std::string pathOf(const H5::H5Object& obj);

}  // namespace dcgplan::io::h5

#pragma once
// A function's arguments read by name from *args and **kwargs, each checked with a one-line
// TypeError or ValueError that names the argument (pybind11's own, for a call that matches no
// signature, prints the whole signature): "plan() got an unexpected keyword argument 'seeds'
// (did you mean 'seed'?)", "time_limit must be a number, not str ('5')", "seed must be at least
// 0, not -1".

#include <pybind11/pybind11.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dcgplan::python {

namespace py = pybind11;

class Arguments {
 public:
  // `names` in the order they may be given by position; the first `positional` may be.
  Arguments(std::string function, std::vector<std::string> names, std::size_t positional, const py::args& args,
            const py::kwargs& kwargs);

  // The argument's value; None when it was not given.
  py::object get(const std::string& name) const;
  bool given(const std::string& name) const { return !get(name).is_none(); }

  std::optional<std::int64_t> integer(const std::string& name, std::int64_t least) const;
  std::optional<double> number(const std::string& name) const;  // an int or a float (never a bool)
  std::optional<double> numberAtLeast(const std::string& name, double least) const;
  std::optional<double> positive(const std::string& name) const;
  std::optional<bool> flag(const std::string& name) const;  // True or False
  std::optional<std::string> text(const std::string& name) const;
  std::optional<std::filesystem::path> path(const std::string& name) const;      // a str or os.PathLike
  std::optional<std::vector<std::string>> texts(const std::string& name) const;  // a list or tuple of str
  // {str: value}: values of str, int or float as text (planner parameters).
  std::map<std::string, std::string> textMap(const std::string& name) const;
  // {str: number or bool} (controller keys; True and False as 1 and 0).
  std::map<std::string, double> numberMap(const std::string& name) const;

 private:
  [[noreturn]] void wrongType(const std::string& name, const py::handle& value, const std::string& expected) const;

  std::string function_;
  std::vector<std::string> names_;
  std::map<std::string, py::object> values_;
};

// "str ('5')", "int (3)", "list": a value's type, and a short repr of a simple one.
std::string describe(const py::handle& value);

}  // namespace dcgplan::python

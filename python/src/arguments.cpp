// Arguments read by name, with messages that name them.
#include "arguments.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

namespace dcgplan::python {

namespace {

bool isBool(const py::handle& v) { return PyBool_Check(v.ptr()) != 0; }
bool isInt(const py::handle& v) { return PyLong_Check(v.ptr()) != 0 && !isBool(v); }
bool isNumber(const py::handle& v) { return isInt(v) || PyFloat_Check(v.ptr()) != 0; }

std::string typeName(const py::handle& value) { return py::str(py::type::handle_of(value).attr("__name__")); }

}  // namespace

std::string describe(const py::handle& value) {
  const std::string type = typeName(value);
  if (PyUnicode_Check(value.ptr()) || isNumber(value) || isBool(value)) {
    std::string text = py::repr(value);
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return type + " (" + text + ")";
  }
  return type;
}

Arguments::Arguments(std::string function, std::vector<std::string> names, std::size_t positional, const py::args& args,
                     const py::kwargs& kwargs)
    : function_(std::move(function)), names_(std::move(names)) {
  if (args.size() > positional) {
    std::string list;
    for (std::size_t i = 0; i < positional; ++i) list += (i ? ", " : "") + names_[i];
    throw py::type_error(function_ + "() takes at most " + std::to_string(positional) + " positional arguments (" +
                         list + "), got " + std::to_string(args.size()) + "; give the others by keyword");
  }
  for (std::size_t i = 0; i < args.size(); ++i) values_[names_[i]] = py::reinterpret_borrow<py::object>(args[i]);
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (std::find(names_.begin(), names_.end(), name) == names_.end()) {
      std::string message = function_ + "() got an unexpected keyword argument '" + name + "'";
      const py::list close = py::module_::import("difflib").attr("get_close_matches")(name, py::cast(names_), 1);
      if (!close.empty()) message += " (did you mean '" + py::str(close[0]).cast<std::string>() + "'?)";
      throw py::type_error(message);
    }
    if (values_.count(name)) throw py::type_error(function_ + "() got multiple values for argument '" + name + "'");
    values_[name] = py::reinterpret_borrow<py::object>(value);
  }
}

py::object Arguments::get(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? py::none() : it->second;
}

void Arguments::wrongType(const std::string& name, const py::handle& value, const std::string& expected) const {
  throw py::type_error(name + " must be " + expected + ", not " + describe(value));
}

std::optional<std::int64_t> Arguments::integer(const std::string& name, std::int64_t least) const {
  const py::object v = get(name);
  if (v.is_none()) return std::nullopt;
  if (!isInt(v)) wrongType(name, v, "an int");
  const py::int_ big = py::reinterpret_borrow<py::int_>(v);
  if (py::bool_(big < py::int_(least)))
    throw py::value_error(name + " must be at least " + std::to_string(least) + ", not " + std::string(py::str(v)));
  int overflow = 0;
  const long long value = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow != 0) throw py::value_error(name + " is too large: " + std::string(py::str(v)));
  return value;
}

std::optional<double> Arguments::number(const std::string& name) const {
  const py::object v = get(name);
  if (v.is_none()) return std::nullopt;
  if (!isNumber(v)) wrongType(name, v, "a number (int or float)");
  const double value = v.cast<double>();
  if (!std::isfinite(value)) throw py::value_error(name + " must be finite, not " + std::string(py::str(v)));
  return value;
}

std::optional<double> Arguments::numberAtLeast(const std::string& name, double least) const {
  const std::optional<double> value = number(name);
  if (value && *value < least)
    throw py::value_error(name + " must be " +
                          (least == 0 ? "0 or more" : "at least " + std::string(py::str(py::float_(least)))) +
                          ", not " + std::string(py::str(get(name))));
  return value;
}

std::optional<double> Arguments::positive(const std::string& name) const {
  const std::optional<double> value = number(name);
  if (value && !(*value > 0))
    throw py::value_error(name + " must be greater than 0, not " + std::string(py::str(get(name))));
  return value;
}

std::optional<bool> Arguments::flag(const std::string& name) const {
  const py::object v = get(name);
  if (v.is_none()) return std::nullopt;
  if (!isBool(v)) wrongType(name, v, "True or False");
  return v.cast<bool>();
}

std::optional<std::string> Arguments::text(const std::string& name) const {
  const py::object v = get(name);
  if (v.is_none()) return std::nullopt;
  if (!PyUnicode_Check(v.ptr())) wrongType(name, v, "a str");
  return v.cast<std::string>();
}

std::optional<std::filesystem::path> Arguments::path(const std::string& name) const {
  const py::object v = get(name);
  if (v.is_none()) return std::nullopt;
  if (!PyUnicode_Check(v.ptr()) && !py::hasattr(v, "__fspath__")) wrongType(name, v, "a path (str or os.PathLike)");
  return std::filesystem::path(py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>());
}

std::optional<std::vector<std::string>> Arguments::texts(const std::string& name) const {
  const py::object v = get(name);
  if (v.is_none()) return std::nullopt;
  if (!PyList_Check(v.ptr()) && !PyTuple_Check(v.ptr())) wrongType(name, v, "a list of str");
  std::vector<std::string> out;
  for (const py::handle item : v) {
    if (!PyUnicode_Check(item.ptr())) throw py::type_error(name + " must be a list of str; it holds " + describe(item));
    out.push_back(item.cast<std::string>());
  }
  return out;
}

std::map<std::string, std::string> Arguments::textMap(const std::string& name) const {
  const py::object v = get(name);
  std::map<std::string, std::string> out;
  if (v.is_none()) return out;
  if (!PyDict_Check(v.ptr())) wrongType(name, v, "a dict {name: value}");
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(v)) {
    if (!PyUnicode_Check(key.ptr())) throw py::type_error(name + ": keys must be str, not " + describe(key));
    if (!PyUnicode_Check(value.ptr()) && !isNumber(value))
      throw py::type_error(name + "['" + key.cast<std::string>() + "'] must be a str or a number, not " +
                           describe(value));
    out[key.cast<std::string>()] = py::str(value);
  }
  return out;
}

std::map<std::string, double> Arguments::numberMap(const std::string& name) const {
  const py::object v = get(name);
  std::map<std::string, double> out;
  if (v.is_none()) return out;
  if (!PyDict_Check(v.ptr())) wrongType(name, v, "a dict {key: number}");
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(v)) {
    if (!PyUnicode_Check(key.ptr())) throw py::type_error(name + ": keys must be str, not " + describe(key));
    if (!isNumber(value) && !isBool(value))
      throw py::type_error(name + "['" + key.cast<std::string>() + "'] must be a number or True/False, not " +
                           describe(value));
    out[key.cast<std::string>()] = value.cast<double>();
  }
  return out;
}

}  // namespace dcgplan::python

// Input errors as Python exceptions that carry every FILE:LINE:COLUMN diagnostic.
#include "bindings.hpp"
#include "dcgplan/io/result_file.hpp"

namespace dcgplan::python {

namespace {

const char* className(ErrorClass error_class) {
  switch (error_class) {
    case ErrorClass::kScenario: return "ScenarioError";
    case ErrorClass::kResultFile: return "ResultFileError";
    case ErrorClass::kInput: break;
  }
  return "InputError";
}

// A new exception class dcgplan.NAME derived from `base`.
py::object exceptionClass(py::module_& m, const char* name, py::handle base, const char* doc) {
  const std::string qualified = std::string("dcgplan.") + name;
  auto cls = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base.ptr(), nullptr));
  if (!cls) throw py::error_already_set();
  m.attr(name) = cls;
  return cls;
}

}  // namespace

void setInputError(ErrorClass error_class, const InputError& error) {
  const py::object cls = py::module_::import("dcgplan").attr(className(error_class));
  py::object exception = cls(py::str(error.what()));
  py::list diagnostics;
  for (const Diagnostic& d : error.diagnostics()) diagnostics.append(py::cast(d));
  exception.attr("diagnostics") = diagnostics;
  PyErr_SetObject(cls.ptr(), exception.ptr());
}

void raiseInputError(ErrorClass error_class, const InputError& error) {
  setInputError(error_class, error);
  throw py::error_already_set();
}

void bindErrors(py::module_& m) {
  py::class_<Diagnostic>(m, "Diagnostic", "One problem in an input: where it is and what is wrong.")
      .def_readonly("file", &Diagnostic::file, "The file as it was named ('' when the input is not a file).")
      .def_readonly("line", &Diagnostic::line, "1-based line (0 when unknown).")
      .def_readonly("column", &Diagnostic::column, "1-based column (0 when unknown).")
      .def_readonly("key", &Diagnostic::key, "Dotted path of the offending key, e.g. 'robots[0].start' (may be '').")
      .def_readonly("message", &Diagnostic::message, "What is wrong.")
      .def("__str__", &Diagnostic::format, "FILE:LINE:COLUMN: key: message (unknown parts left out).")
      .def("__repr__", [](const Diagnostic& d) { return "<dcgplan.Diagnostic " + d.format() + ">"; });

  const py::object input_error = exceptionClass(
      m, "InputError", PyExc_ValueError,
      "Bad input (a ValueError). str(error) is every diagnostic, one per line, as FILE:LINE:COLUMN: key: message;\n"
      "error.diagnostics is the list of dcgplan.Diagnostic.");
  exceptionClass(m, "ScenarioError", input_error,
                 "A scenario that cannot be planned: YAML, schema or semantic errors, a start state that violates\n"
                 "the scenario's constraints, a goal out of reach (an InputError).");
  exceptionClass(m, "ResultFileError", input_error,
                 "A file that is not a readable dcgplan result file (an InputError).");

  // Anything else the library reports as bad input, and result files that cannot be written.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      setInputError(ErrorClass::kInput, e);
    } catch (const ResultWriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
}

}  // namespace dcgplan::python

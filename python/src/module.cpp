// continuum._continuum: the bindings of the project's libraries; the package
// continuum (python/continuum/__init__.py) re-exports them with its
// pure-Python part. docs/python.md describes the API.
#include <cstdlib>

#include "common.hpp"

namespace continuum::py {

pyb::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return pyb::none();
    case nlohmann::json::value_t::boolean:
      return pyb::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return pyb::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return pyb::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return pyb::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return pyb::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      pyb::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      pyb::dict d;
      for (const auto& [k, v] : j.items()) d[pyb::str(k)] = to_python(v);
      return d;
    }
    default:
      return pyb::none();
  }
}

void raise_error(const char* name, const pyb::tuple& args) {
  pyb::object cls = pyb::module_::import("continuum.errors").attr(name);
  pyb::object err = cls(*args);
  PyErr_SetObject(cls.ptr(), err.ptr());
  throw pyb::error_already_set();
}

std::string bin_dir() {
  if (const char* d = std::getenv("CONTINUUM_BIN_DIR"); d && *d) return d;
  return CONTINUUM_PY_BIN_DIR;
}

std::string config_dir() {
  if (const char* d = std::getenv("CONTINUUM_CONFIG_DIR"); d && *d) return d;
  return CONTINUUM_PY_CONFIG_DIR;
}

}  // namespace continuum::py

PYBIND11_MODULE(_continuum, m) {
  namespace cp = continuum::py;
  m.doc() =
      "Bindings of Continuum's C++ libraries (team configs, the pre-flight check, the "
      "designer, the launcher). Use the package `continuum`, which re-exports them.";
  m.def("bin_dir", &cp::bin_dir,
        "Where the module finds continuum-sim, -agent and -monitor: $CONTINUUM_BIN_DIR, else the "
        "build's bin/.");
  m.def("config_dir", &cp::config_dir,
        "The shipped configs: $CONTINUUM_CONFIG_DIR, else the source tree's config/.");
  m.attr("source_dir") = CONTINUUM_PY_SOURCE_DIR;
  cp::bind_team(m);
  cp::bind_flight(m);
  cp::bind_mcap(m);
}

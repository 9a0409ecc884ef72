// What the module's source files share: nlohmann::json to Python, the typed
// exceptions of continuum.errors, and where the project's programs and
// configs are.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>

namespace continuum::py {

namespace pyb = pybind11;

/// A JSON value as Python's json.loads would give it (int stays int).
pyb::object to_python(const nlohmann::json& j);

/// Raises continuum.errors.<name>(*args) as a Python exception.
[[noreturn]] void raise_error(const char* name, const pyb::tuple& args);
[[noreturn]] inline void raise_error(const char* name, const std::string& message) {
  raise_error(name, pyb::make_tuple(message));
}

/// $CONTINUUM_BIN_DIR, else the build's bin/ (a compile definition).
std::string bin_dir();
/// $CONTINUUM_CONFIG_DIR, else the source tree's config/.
std::string config_dir();

void bind_team(pyb::module_& m);
void bind_flight(pyb::module_& m);
void bind_mcap(pyb::module_& m);

}  // namespace continuum::py

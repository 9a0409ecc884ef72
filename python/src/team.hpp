// continuum.Team: a team configuration as the tools load it, a file and the
// --set overrides applied to it, so that a check or a flight of the team is
// exactly `continuum-plan check FILE --set ...` or `continuum-launch FILE --set ...`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "process.hpp"

namespace continuum::py {

struct Team {
  std::string path;               ///< the file the tools load
  std::vector<std::string> sets;  ///< --set overrides, in order
  /// A generated or designed team's file lives here while any Team refers to it.
  std::shared_ptr<launch::TempDir> owned;
  TeamConfig cfg;

  /// Loads path with sets (raises continuum.ConfigError).
  static Team load(std::string path, std::vector<std::string> sets,
                   std::shared_ptr<launch::TempDir> owned = nullptr);
};

}  // namespace continuum::py

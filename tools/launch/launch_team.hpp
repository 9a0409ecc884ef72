// The whole of continuum-launch after its command line and config: the
// checks before anything starts (preflight.hpp), then --emit-compose,
// --mission-only or the run of the team (team_run.hpp). The CLI (main.cpp)
// and the Python module (python/) call it; neither prints the result here:
// main.cpp prints it with --json, the module returns it.
#pragma once

#include <optional>
#include <string>

#include "continuum/config.hpp"
#include "launcher.hpp"
#include "process.hpp"

namespace continuum::launch {

/// Where a launched run's lines go: the children's captured stdout and
/// stderr and the launcher's own lines (Team(out_fd, err_fd)).
struct LaunchOutput {
  int out_fd = -1;  ///< -1: stdout, or stderr with --json (the CLI's choice)
  int err_fd = -1;  ///< -1: stderr
};

/// How launch_team ended.
struct LaunchEnd {
  int exit_status = kExitFailure;
  /// Why nothing was started (printed after "continuum-launch: "); empty when
  /// the team ran, or with --emit-compose / --mission-only.
  std::string refusal;
  /// The run's result (what --json prints); none unless the team was started.
  std::optional<RunResult> result;
};

/// Runs what `opt` asks for with `cfg` (loaded from opt.config with opt.sets).
/// The signals that stop a run come through `signals`; a bin_dir left empty
/// is the running executable's directory.
LaunchEnd launch_team(Options opt, TeamConfig cfg, SignalWatch& signals,
                      const LaunchOutput& output = {});

}  // namespace continuum::launch

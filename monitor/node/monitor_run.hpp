// One monitor run on DDS: makes the MonitorNode, drains its readers into the
// Session until the flight ends, the --timeout passes or a signal stops it,
// renews the participant when a handshake stalls (secured), writes the ready
// file and draws the live view. Each participant's teardown is bounded
// (kTeardownLimit_s, node/bounded.hpp). The wall-clock rules are the library's
// RunPacer; this loop only moves samples and lines.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "continuum/config.hpp"
#include "continuum/monitor/session.hpp"
#include "recording.hpp"

namespace continuum::monitor {

struct MonitorRunOptions {
  int domain = 0;
  std::string security;         ///< DDS Security identity directory; empty: none
  bool subscribe_truth = true;  ///< false with --no-truth
  std::string ready_file;       ///< created once every reader matched; empty: none
  double timeout_s = 0.0;       ///< wall time; 0: never
  bool show_live = false;       ///< draw the live view
  bool live_on_stderr = false;  ///< with --json the summary owns stdout
  std::optional<std::size_t> live_rows;
  Recording* recording =
      nullptr;  ///< --record, --foxglove: where every sample also goes; none: nullptr
};

struct MonitorRunResult {
  bool interrupted = false;
  bool timed_out = false;
  std::uint64_t samples_lost = 0;  ///< by the DDS writers, before this monitor had them
  /// A participant's teardown did not return within kTeardownLimit_s: its
  /// thread is still running, and the process must end with std::_Exit.
  bool teardown_hung = false;
};

/// Throws dds::DdsError when DDS fails.
MonitorRunResult run_monitor(Session& session, const TeamConfig& cfg, const MonitorRunOptions& opt,
                             const std::atomic<bool>& stop);

}  // namespace continuum::monitor

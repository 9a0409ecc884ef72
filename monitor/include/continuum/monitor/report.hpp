// The monitor's verdict: exit status, JSON summary and human-readable summary
// (the live view is live_view.hpp). DDS-free, so all of it is unit-tested.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "continuum/monitor/assembler.hpp"
#include "continuum/monitor/evaluator.hpp"
#include "continuum/monitor/judge.hpp"

namespace continuum::monitor {

/// What the run itself knows beyond the judged samples.
struct RunInfo {
  bool flight_ended = false;  ///< every agent reported mission_complete
  bool interrupted = false;   ///< SIGINT / SIGTERM
  bool timed_out = false;     ///< --timeout
  PositionSource source = PositionSource::kAuto;
  std::optional<double> mission_start_time_s;
  std::optional<double> land_cut_plan_time_s;  ///< MissionPhase::cut_at_plan_time_s
  std::size_t dropped_samples = 0;             ///< ticks that never completed
  std::optional<std::uint32_t> contacts;       ///< from the latest ground truth
  std::set<int> crashed;
  std::map<int, FlightMode> last_mode;
  std::map<int, bool> mission_complete;
};

/// The judged samples must cover the plan up to this much at either end, and
/// no two consecutive ones may be farther apart (s): six state periods at the
/// default 60 Hz. Ground truth and states are lossless, so a larger gap means
/// the record is broken, not that the flight was fine in between.
inline constexpr double kCoverageTolerance_s = 0.1;

struct Verdict {
  enum class Status { kHeld, kViolated, kIncomplete, kBadInput };
  Status status = Status::kIncomplete;
  int exit_code = 3;   ///< 0 held, 1 violated, 2 bad input, 3 incomplete
  std::string reason;  ///< one line, for people
};
const char* to_string(Verdict::Status s);

/// Violated (1) whenever a violation was seen in a finished flight; otherwise
/// held (0) only if the flight ended and the judged samples cover plan time
/// [0, duration] (or up to an ordered landing) within kCoverageTolerance_s
/// without a larger gap; an interrupted or timed-out run, or a finished one
/// with a gap in its record, is incomplete (3).
Verdict decide(const Evaluator& ev, const Judge& j, const RunInfo& run);

/// The pre-flight line: Theorem 1 for the team and its plan, as continuum-plan
/// check judges it (a local-mode team with the propagated bound A_i delta_l,
/// "UNSAFE IN LOCAL MODE" when its plan does not fit it); empty for a single
/// vehicle.
std::string preflight_line(const Evaluator& ev);

/// The summary object (keys in docs/monitor.md).
nlohmann::json report_json(const Evaluator& ev, const Judge& j, const RunInfo& run,
                           const Verdict& v);
/// The same for people: a table per constraint, per phase, per agent.
std::string report_text(const Evaluator& ev, const Judge& j, const RunInfo& run, const Verdict& v);

}  // namespace continuum::monitor

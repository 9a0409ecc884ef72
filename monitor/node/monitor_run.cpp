#include "monitor_run.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <vector>

#include "continuum/handshakes.hpp"
#include "continuum/monitor/run_pacer.hpp"
#include "continuum/node/bounded.hpp"
#include "monitor_node.hpp"

namespace continuum::monitor {

namespace {

bool colour_ok(int fd) {
  const char* term = std::getenv("TERM");
  return ::isatty(fd) && std::getenv("NO_COLOR") == nullptr &&
         !(term && std::string(term) == "dumb");
}

// The live view's room, read again at every refresh: the terminal may have
// been resized since the last.
LiveLayout layout_of(int fd, bool tty, std::optional<std::size_t> live_rows) {
  winsize ws{};
  const bool known = tty && ::ioctl(fd, TIOCGWINSZ, &ws) == 0;
  return live_layout(tty, known ? ws.ws_col : 0, known ? ws.ws_row : 0, std::getenv("COLUMNS"),
                     std::getenv("LINES"), live_rows);
}

// In place on a terminal; appended, with a blank line after, into a pipe or file.
std::string frame(const std::vector<std::string>& lines, bool tty, std::size_t drawn_lines) {
  if (tty) return redraw(lines, drawn_lines);
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out + "\n";
}

// What discovery has not delivered, so a stalled start says where.
void say_unmatched(const MonitorNode& node) {
  const auto missing = node.unmatched();
  std::string list;
  for (std::size_t i = 0; i < missing.size() && i < 12; ++i) list += (i ? ", " : "") + missing[i];
  if (missing.size() > 12) list += " and " + std::to_string(missing.size() - 12) + " more";
  if (!missing.empty())
    std::fprintf(stderr, "continuum-monitor: not matched yet: %s\n", list.c_str());
}

// The node's participant leaves on a thread of its own, for at most
// kTeardownLimit_s: a Fast DDS deadlock there must not hold the monitor.
// False when it is left behind.
bool tear_down(std::unique_ptr<MonitorNode> node, const char* which) {
  std::shared_ptr<MonitorNode> owned = std::move(node);
  if (node::returns_within([owned = std::move(owned)]() mutable { owned.reset(); },
                           kTeardownLimit_s))
    return true;
  std::fprintf(stderr,
               "continuum-monitor: %s participant has not left after %.0f s (a Fast DDS deadlock "
               "in its teardown, eProsima/Fast-DDS#6502); going on without it\n",
               which, kTeardownLimit_s);
  return false;
}

}  // namespace

MonitorRunResult run_monitor(Session& session, const TeamConfig& cfg, const MonitorRunOptions& opt,
                             const std::atomic<bool>& stop) {
  const int live_fd = opt.live_on_stderr ? STDERR_FILENO : STDOUT_FILENO;
  FILE* live_out = opt.live_on_stderr ? stderr : stdout;
  const bool tty = ::isatty(live_fd);
  const bool colour = colour_ok(live_fd);
  RunPacerOptions pace;
  // In place on a terminal at ~4 Hz; appended once a second into a pipe or file.
  pace.live_period_s = tty ? 0.25 : 1.0;
  pace.timeout_s = opt.timeout_s;
  RunPacer pacer(pace);
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto now_s = [start] { return std::chrono::duration<double>(clock::now() - start).count(); };

  MonitorRunResult result;
  auto make_node = [&] {
    return std::make_unique<MonitorNode>(opt.domain, session.evaluator().ids(), opt.subscribe_truth,
                                         cfg, opt.security, opt.recording);
  };
  auto node = make_node();
  auto drain = [&](std::chrono::milliseconds timeout) {
    Inbox in = node->take(timeout);
    for (const auto& m : in.missions) session.on_mission(m);
    for (const auto& t : in.truths) session.on_truth(t);
    for (const auto& s : in.states) session.on_state(s);
    if (opt.recording) opt.recording->drain();
    for (int id : node->take_lost()) {
      session.on_agent_lost(id);
      if (opt.recording)
        opt.recording->on_event(opt.recording->newest_s(), record::foxglove::LogLevel::kError,
                                "agent " + std::to_string(id) + " lost");
    }
    for (const auto& [id, n] : node->take_deadline_misses()) session.on_state_deadline(id, n);
  };
  // Secured: a handshake Fast DDS 2.9.1 never completes (docs/security.md)
  // is worked around with a new participant, while the monitor still waits.
  ParticipantRenewal renewal(
      {cfg.security.renew_after_s, opt.security.empty() ? 0 : cfg.security.max_renewals});
  std::size_t drawn_lines = 0;
  bool ready_written = opt.ready_file.empty();
  while (true) {
    if (renewal.enabled() && !renewal.served()) {
      const auto stalled = node->stalled_handshakes(renewal.options().after_s);
      if (renewal.due(node->all_matched(), stalled.size())) {
        std::fprintf(stderr, "continuum-monitor: not matched yet, and %s\n",
                     renewal_line(stalled, "this monitor's", renewal).c_str());
        drain(std::chrono::milliseconds(0));  // what the old participant still holds
        result.samples_lost += node->samples_lost();
        // Its participant goes first (one per process), unless its teardown hangs.
        if (!tear_down(std::move(node), "its old")) result.teardown_hung = true;
        node = make_node();
        session.on_stream_restart();
        std::fprintf(stderr,
                     "continuum-monitor: its new participant is up; waiting for the team\n");
        pacer.restart_wait_notes(now_s());
      }
    }
    if (!ready_written && node->all_matched()) {
      std::ofstream(opt.ready_file) << "ready\n";
      ready_written = true;
    }
    if (!ready_written && pacer.wait_note_due(now_s())) say_unmatched(*node);
    drain(std::chrono::milliseconds(50));
    session.process();
    const double now = now_s();
    if (session.bad_input()) break;
    if (stop.load()) {
      result.interrupted = true;
      break;
    }
    if (pacer.timed_out(now)) {
      result.timed_out = true;
      break;
    }
    // The last ground truth may trail the last states a little.
    if (session.flight_ended() && pacer.may_end(now, session.pending())) break;
    if (opt.show_live && session.states_seen() && pacer.draw_due(now)) {
      const auto lines = session.live_view(colour, layout_of(live_fd, tty, opt.live_rows));
      std::fputs(frame(lines, tty, drawn_lines).c_str(), live_out);
      std::fflush(live_out);
      drawn_lines = lines.size();
    }
  }
  result.samples_lost += node->samples_lost();
  if (!tear_down(std::move(node), "its")) result.teardown_hung = true;
  if (opt.show_live) {
    const auto lines = session.live_view(colour, layout_of(live_fd, tty, opt.live_rows));
    // A terminal keeps a blank line below the last frame, as a pipe does.
    std::fputs((frame(lines, tty, drawn_lines) + (tty ? "\n" : "")).c_str(), live_out);
    std::fflush(live_out);
  }
  return result;
}

}  // namespace continuum::monitor

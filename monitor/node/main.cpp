// continuum-monitor: judges a flight against the paper's four constraints
// while it runs, and says whether they held (docs/monitor.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>

#include "continuum/dds/dds.hpp"
#include "continuum/dds/grants.hpp"
#include "continuum/monitor/report.hpp"
#include "continuum/monitor/session.hpp"
#include "continuum/node/preamble.hpp"
#include "continuum/record/mcap_writer.hpp"
#include "continuum/record/ws_protocol.hpp"
#include "foxglove_server.hpp"
#include "monitor_run.hpp"

namespace {

namespace cm = continuum::monitor;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// The monitor's own options, beside the common ones.
struct Cli {
  bool json = false, live = false, no_live = false, no_truth = false;
  std::string ready_file, json_file, log, record, record_compression = "zstd", foxglove;
  double timeout_s = 0.0, truth_wait_s = 1.0;
  std::optional<std::size_t> live_rows;
};

void add_options(CLI::App& app, Cli& c) {
  app.add_flag("--json", c.json, "print the summary as one JSON object on stdout");
  app.add_option("--json-file", c.json_file, "also write the JSON summary to this file");
  app.add_option("--log", c.log,
                 "CSV of every sample (one row per agent); a sidecar LOG.meta.json is written next "
                 "to it (run.csv -> run.meta.json)");
  app.add_option("--record", c.record,
                 "record the flight as an MCAP file: every team topic, the scene, margins and "
                 "events, for Foxglove (docs/foxglove.md)");
  app.add_option("--record-compression", c.record_compression, "chunk compression: zstd or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  app.add_option("--foxglove", c.foxglove,
                 "serve the flight live to Foxglove or Lichtblick over the Foxglove WebSocket "
                 "protocol on [HOST:]PORT (HOST default 127.0.0.1; 0.0.0.0: every interface): the "
                 "channels of --record, log time the simulated time (docs/foxglove.md)");
  auto* live_opt = app.add_flag("--live", c.live,
                                "live status table (default when stdout is a terminal and --json "
                                "is not given; on stderr with --json)");
  auto* no_live_opt = app.add_flag("--no-live", c.no_live, "no live status table");
  live_opt->excludes(no_live_opt);
  app.add_option("--live-rows", c.live_rows,
                 "at most this many lines of live view (default: the terminal's height less one, "
                 "from the terminal, else $LINES, else 24; never more than that on a terminal); "
                 "a team whose table does not fit is shown as a summary and its worst agents")
      ->check(CLI::Range(1, 100000));
  app.add_option("--timeout", c.timeout_s,
                 "give up after this many wall-clock seconds (exit 3 with the summary so far; "
                 "15 s later exit 3 without one if a DDS call has not returned); 0: never")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ready-file", c.ready_file,
                 "create this file once every agent's state (and the ground truth) is matched; "
                 "continuum-launch starts the flight only then, so no sample is missed");
  app.add_flag(
      "--no-truth", c.no_truth,
      "judge the agents' own position estimates; do not read ground truth (a real flight)");
  app.add_option("--truth-wait", c.truth_wait_s,
                 "without --no-truth: switch to the estimates when states spanning this much "
                 "simulated time (s) arrived and no ground truth did")
      ->check(CLI::PositiveNumber);
}

// Exit 2 for a path we could never write or an address we could never
// listen on, before the flight rather than after.
std::string unwritable(const Cli& c) {
  if (!c.foxglove.empty()) {
    try {
      continuum::record::parse_listen_address(c.foxglove);
    } catch (const std::invalid_argument& e) {
      return std::string("--foxglove ") + e.what();
    }
  }
  for (const std::string* p : {&c.json_file, &c.log, &c.record}) {
    const std::filesystem::path dir = std::filesystem::path(*p).parent_path();
    if (!p->empty() && !dir.empty() && !std::filesystem::is_directory(dir))
      return *p + ": directory does not exist";
  }
  return {};
}

// Ends the process at --timeout + kExitGrace_s even if a DDS call never
// returns (a participant's teardown can block): a monitor that a launcher or
// a test waits for always exits. Declared before the run, so that it outlives
// it; its destructor stops it.
std::jthread exit_watchdog(double timeout_s) {
  const auto deadline_s = cm::exit_deadline_s(timeout_s);
  if (!deadline_s) return {};
  return std::jthread([limit_s = *deadline_s](std::stop_token stop) {
    std::mutex m;
    std::condition_variable_any cv;
    std::unique_lock<std::mutex> lock(m);
    // Woken early only by the stop the jthread's destructor requests.
    cv.wait_for(lock, stop, std::chrono::duration<double>(limit_s), [] { return false; });
    if (stop.stop_requested()) return;
    std::fprintf(stderr,
                 "continuum-monitor: still running %.0f s after its --timeout: a DDS call has "
                 "not returned; exiting without a summary (exit 3)\n",
                 cm::kExitGrace_s);
    std::fflush(stderr);
    std::_Exit(3);
  });
}

// The verdict, the summary (stdout, --json-file) and the exit status.
int finish(cm::Session& session, const Cli& c, const cm::MonitorRunResult& run, cm::Recording* rec,
           const continuum::record::WsProtocol* live) {
  cm::Verdict verdict;
  nlohmann::json summary;
  try {
    verdict = session.finish(run.interrupted, run.timed_out);
    summary = session.summary_json(verdict);
    summary["dds_samples_lost"] = run.samples_lost;
    if (rec) {
      rec->on_event(rec->newest_s(),
                    verdict.exit_code == 0 ? continuum::record::foxglove::LogLevel::kInfo
                                           : continuum::record::foxglove::LogLevel::kError,
                    std::string("verdict: ") + cm::to_string(verdict.status) +
                        (verdict.reason.empty() ? "" : " (" + verdict.reason + ")"));
      rec->close();
      if (const auto r = rec->summary(); !r.is_null()) summary["recording"] = r;
    }
    if (live) summary["foxglove"] = live->summary();
    if (!c.json_file.empty()) cm::write_json_file(c.json_file, summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "continuum-monitor: %s\n", e.what());
    return 2;
  }
  if (c.json)
    std::cout << summary.dump(2) << std::endl;
  else
    std::cout << session.summary_text(verdict) << std::flush;
  if (run.samples_lost > 0)
    std::fprintf(stderr,
                 "continuum-monitor: %llu samples were dropped by their writers before this "
                 "monitor had them (it fell more than 512 samples behind); judged without them\n",
                 static_cast<unsigned long long>(run.samples_lost));
  if (verdict.exit_code != 0)
    std::fprintf(stderr, "continuum-monitor: %s\n", verdict.reason.c_str());
  return verdict.exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "continuum-monitor: judges a continuum-deformation flight against the four constraints "
      "(containment, collision avoidance, local and global deviation) and the config's obstacles, "
      "if any, from the agents' states and "
      "the simulator's ground truth; runs until every agent reports mission_complete.\n"
      "Exit status: 0 every constraint held, 1 one was violated, 2 bad input, 3 interrupted, "
      "timed out or an incomplete record, 4 DDS failure."};
  continuum::node::CommonOptions common;
  continuum::node::add_common_options(app, common);
  Cli c;
  add_options(app, c);
  auto pre = continuum::node::start(
      app, argc, argv, "continuum-monitor", common,
      [](const continuum::TeamConfig&) { return std::string(continuum::dds::kMonitorIdentity); },
      [&c](const continuum::TeamConfig&) { return unwritable(c); });
  if (!pre.config) return pre.exit_status;
  const continuum::TeamConfig& cfg = *pre.config;
  cm::SessionOptions opt;
  opt.source = c.no_truth ? cm::PositionSource::kEstimate : cm::PositionSource::kAuto;
  opt.truth_wait_s = c.truth_wait_s;
  opt.log_path = c.log;
  std::unique_ptr<cm::Session> session;
  // The live view's protocol outlives its server and the recording, which
  // writes into it; the recording comes after the session: it holds the
  // session's evaluator.
  std::unique_ptr<continuum::record::WsProtocol> live;
  std::unique_ptr<cm::FoxgloveServer> server;
  std::unique_ptr<cm::Recording> rec;
  opt.on_evaluated = [&rec](const cm::Sample& s, const cm::Evaluation& e) {
    if (rec) rec->on_sample(s, e);
  };
  try {
    session = std::make_unique<cm::Session>(cfg, opt);
    if (!c.foxglove.empty()) {
      continuum::record::WsOptions wopt;
      wopt.metadata = {{"config", cfg.file},
                       {"agents", std::to_string(cfg.agents.size())},
                       {"dimension", std::to_string(cfg.team.dimension)},
                       {"log_time", "simulated time (ns since the simulator's start)"}};
      wopt.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch() /
                                       std::chrono::milliseconds(1));
      live = std::make_unique<continuum::record::WsProtocol>(wopt);
    }
    if (!c.record.empty() || live) {
      continuum::record::McapOptions mopt;
      mopt.compression = continuum::record::compression_from_string(c.record_compression);
      rec = std::make_unique<cm::Recording>(c.record, live.get(), cfg, session->evaluator(), mopt);
    }
    if (live) {
      server = std::make_unique<cm::FoxgloveServer>(
          *live, continuum::record::parse_listen_address(c.foxglove));
      std::fprintf(stderr,
                   "continuum-monitor: Foxglove live view on %s (Foxglove or Lichtblick: Open "
                   "connection, Foxglove WebSocket, this URL)\n",
                   server->url().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "continuum-monitor: %s\n", e.what());
    return 2;
  }
  if (const std::string line = cm::preflight_line(session->evaluator()); !line.empty())
    std::fprintf(stderr, "continuum-monitor: %s\n", line.c_str());
  cm::MonitorRunOptions run;
  run.domain = common.domain;
  run.security = common.security;
  run.subscribe_truth = !c.no_truth;
  run.ready_file = c.ready_file;
  run.timeout_s = c.timeout_s;
  // The live table goes where the summary does not.
  run.show_live = c.live || (!c.no_live && !c.json && ::isatty(STDOUT_FILENO));
  run.live_on_stderr = c.json;
  run.live_rows = c.live_rows;
  run.recording = rec.get();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  cm::MonitorRunResult result;
  try {
    const std::jthread watchdog = exit_watchdog(c.timeout_s);
    result = cm::run_monitor(*session, cfg, run, g_stop);
  } catch (const continuum::dds::DdsError& e) {
    // Not 1: that would read as "a constraint was violated".
    std::fprintf(stderr, "continuum-monitor: DDS: %s\n", e.what());
    return 4;
  }
  const int status = finish(*session, c, result, rec.get(), live.get());
  if (result.teardown_hung) {
    // What the left thread holds must not be destroyed under it.
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(status);
  }
  return status;
}

// Team.fly(): the launcher's library (launch_team.hpp) on a thread of its
// own, so that Python's main thread keeps its signals: it waits with the GIL
// released, looks for a Ctrl-C every 50 ms (PyErr_CheckSignals, with the GIL
// briefly held) and hands one on to the launcher as the SIGINT the launcher's
// SignalWatch reads, so the team is torn down as `continuum-launch` tears it
// down. No Python code runs on the launcher's or a DDS thread.
#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <optional>
#include <thread>

#include "common.hpp"
#include "launch_team.hpp"
#include "launcher.hpp"
#include "team.hpp"

namespace continuum::py {

namespace {

using pyb::arg;

// The launcher's thread and what the waiting Python thread may ask of it.
class LaunchThread {
 public:
  LaunchThread(launch::Options opt, TeamConfig cfg, launch::LaunchOutput out)
      : thread_([this, opt = std::move(opt), cfg = std::move(cfg), out]() mutable {
          run(std::move(opt), std::move(cfg), out);
        }) {}
  ~LaunchThread() {
    if (thread_.joinable()) thread_.join();
  }

  /// Waits up to `wait` for the end; true once it has come.
  bool wait_for(std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    return ended_.wait_for(lock, wait, [this] { return done_; });
  }
  /// A SIGINT to the launcher's thread, where its SignalWatch reads it.
  void interrupt() {
    std::unique_lock lock(mutex_);
    ended_.wait(lock, [this] { return accepting_ || done_; });
    if (accepting_) pthread_kill(tid_, SIGINT);
  }
  launch::LaunchEnd join() {
    thread_.join();
    return std::move(end_);
  }
  std::string error() const { return error_; }

 private:
  void run(launch::Options opt, TeamConfig cfg, launch::LaunchOutput out) {
    try {
      // Blocks the signals in this thread only: every thread Fast DDS starts
      // from here inherits the mask, Python's main thread keeps its handler.
      launch::SignalWatch signals({SIGINT, SIGTERM, SIGHUP});
      {
        std::lock_guard lock(mutex_);
        tid_ = pthread_self();
        accepting_ = true;
      }
      ended_.notify_all();
      end_ = launch::launch_team(std::move(opt), std::move(cfg), signals, out);
      {
        std::lock_guard lock(mutex_);
        accepting_ = false;
      }
      signals.take();  // none may stay pending once the mask is restored
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      accepting_ = false;
      error_ = e.what();
    }
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    ended_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable ended_;
  bool done_ = false, accepting_ = false;
  pthread_t tid_{};
  launch::LaunchEnd end_;
  std::string error_;
  std::thread thread_;  // last: started once the rest exists
};

// A file descriptor closed at scope exit.
struct FdGuard {
  int fd = -1;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

pyb::object fly(const Team& t, const std::optional<std::string>& interface, bool realtime,
                std::optional<std::uint64_t> seed, const std::string& record,
                std::optional<double> timeout, const std::string& log, std::optional<int> domain,
                std::optional<double> startup_timeout, const std::vector<std::string>& extra,
                bool verbose) {
  launch::Options opt;
  opt.config = t.path;
  opt.sets = t.sets;
  if (interface) opt.sets.push_back("vehicle.interface=" + *interface);
  if (seed) opt.sets.push_back("simulation.seed=" + std::to_string(*seed));
  opt.sets.insert(opt.sets.end(), extra.begin(), extra.end());
  opt.time_mode = realtime ? TimeMode::kRealtime : TimeMode::kLockstep;
  opt.json = true;
  opt.no_monitor_live = true;
  opt.bin_dir = bin_dir();
  opt.domain = domain;
  if (timeout) opt.timeout_s = *timeout;
  opt.startup_timeout_s = startup_timeout;
  opt.record = record;
  TeamConfig cfg;
  try {
    cfg = load_team_config(opt.config, opt.sets);
  } catch (const yaml::ConfigError& e) {
    raise_error("ConfigError", e.what());
  }
  // The run's own files: the CSV log unless the caller names one, and the
  // team's output lines unless they go to stderr.
  auto tmp = std::make_shared<launch::TempDir>("continuum-fly");
  opt.log = log.empty() ? tmp->path() + "/flight.csv" : log;
  const std::string output_path = tmp->path() + "/output.log";
  FdGuard out;
  if (!verbose) {
    out.fd = ::open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out.fd < 0) raise_error("ContinuumError", "cannot write " + output_path);
  }
  const launch::LaunchOutput where{verbose ? -1 : out.fd, verbose ? -1 : out.fd};

  std::optional<pyb::error_already_set> interrupt;
  launch::LaunchEnd end;
  std::string error;
  {
    LaunchThread run(opt, std::move(cfg), where);
    for (;;) {
      bool done = false;
      {
        pyb::gil_scoped_release nogil;
        done = run.wait_for(std::chrono::milliseconds(50));
      }
      if (done) break;
      if (PyErr_CheckSignals() != 0) {
        // A second Ctrl-C cuts the grace short, as in the CLI.
        interrupt.emplace();
        pyb::gil_scoped_release nogil;
        run.interrupt();
      }
    }
    end = run.join();
    error = run.error();
  }
  if (interrupt) throw std::move(*interrupt);
  if (!error.empty()) raise_error("LaunchError", pyb::make_tuple(error, launch::kExitFailure));
  pyb::object result = end.result ? to_python(launch::result_json(*end.result)) : pyb::none();
  return pyb::module_::import("continuum.results")
      .attr("_flight_or_raise")(end.exit_status, end.refusal, result, opt.log,
                                verbose ? std::string() : output_path, pyb::cast(tmp));
}

}  // namespace

void bind_flight(pyb::module_& m) {
  pyb::class_<launch::TempDir, std::shared_ptr<launch::TempDir>>(
      m, "_TempDir", "A temporary directory, removed when the last reference goes.")
      .def_property_readonly("path", &launch::TempDir::path);
  m.def("_fly", &fly, arg("team"), arg("interface"), arg("realtime"), arg("seed"), arg("record"),
        arg("timeout"), arg("log"), arg("domain"), arg("startup_timeout"), arg("overrides"),
        arg("verbose"));
}

}  // namespace continuum::py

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

// A launched run of a team on its LaunchThread, for Team.fly (which waits
// for it) and Team.launch (whose iterator reads the CSV log meanwhile).
class Run {
 public:
  Run(const Team& t, const std::optional<std::string>& interface, bool realtime,
      std::optional<std::uint64_t> seed, const std::string& record, std::optional<double> timeout,
      const std::string& log, std::optional<int> domain, std::optional<double> startup_timeout,
      const std::vector<std::string>& extra, bool verbose)
      : tmp_(std::make_shared<launch::TempDir>("continuum-fly")) {
    opt_.config = t.path;
    opt_.sets = t.sets;
    if (interface) opt_.sets.push_back("vehicle.interface=" + *interface);
    if (seed) opt_.sets.push_back("simulation.seed=" + std::to_string(*seed));
    opt_.sets.insert(opt_.sets.end(), extra.begin(), extra.end());
    opt_.time_mode = realtime ? TimeMode::kRealtime : TimeMode::kLockstep;
    opt_.json = true;
    opt_.no_monitor_live = true;
    opt_.bin_dir = bin_dir();
    opt_.domain = domain;
    if (timeout) opt_.timeout_s = *timeout;
    opt_.startup_timeout_s = startup_timeout;
    opt_.record = record;
    TeamConfig cfg;
    try {
      cfg = load_team_config(opt_.config, opt_.sets);
    } catch (const yaml::ConfigError& e) {
      raise_error("ConfigError", e.what());
    }
    // The run's own files: the CSV log unless the caller names one, and the
    // team's output lines unless they go to stderr.
    opt_.log = log.empty() ? tmp_->path() + "/flight.csv" : log;
    if (!verbose) {
      output_path_ = tmp_->path() + "/output.log";
      out_fd_ = ::open(output_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (out_fd_ < 0) raise_error("ContinuumError", "cannot write " + output_path_);
    }
    const launch::LaunchOutput where{out_fd_, out_fd_};
    thread_ = std::make_unique<LaunchThread>(opt_, std::move(cfg), where);
  }
  ~Run() {
    if (thread_) {
      pyb::gil_scoped_release nogil;
      thread_->interrupt();
      thread_.reset();
    }
    if (out_fd_ >= 0) ::close(out_fd_);
  }
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  const std::string& log() const { return opt_.log; }
  /// Waits up to `wait_s` (GIL released); true once the run has ended.
  bool wait(double wait_s) {
    if (!thread_ || ended_) return true;
    pyb::gil_scoped_release nogil;
    ended_ = thread_->wait_for(std::chrono::milliseconds(static_cast<long>(wait_s * 1000.0)));
    return ended_;
  }
  /// Asks the launcher to stop, as a Ctrl-C asks continuum-launch.
  void stop() {
    if (!thread_ || ended_) return;
    stopped_ = true;
    pyb::gil_scoped_release nogil;
    thread_->interrupt();
  }
  /// Until the end, handing a Ctrl-C on to the launcher; then the Flight, or
  /// the exception (KeyboardInterrupt after a Ctrl-C).
  pyb::object finish() {
    std::optional<pyb::error_already_set> interrupt;
    while (!wait(0.05))
      if (PyErr_CheckSignals() != 0) {
        interrupt.emplace();  // a second Ctrl-C cuts the grace short, as in the CLI
        pyb::gil_scoped_release nogil;
        thread_->interrupt();
      }
    if (!thread_) raise_error("ContinuumError", "this run has already been finished");
    launch::LaunchEnd end;
    {
      pyb::gil_scoped_release nogil;
      end = thread_->join();
    }
    const std::string error = thread_->error();
    thread_.reset();
    if (out_fd_ >= 0) ::close(out_fd_), out_fd_ = -1;
    if (interrupt) throw std::move(*interrupt);
    // The launcher's signalfd also reads the signals sent to the whole
    // process, so a Ctrl-C may reach it before Python's handler: the team
    // stopped on a signal that was not ours is a KeyboardInterrupt all the same.
    if (!stopped_ && end.result &&
        end.result->outcome == launch::to_string(launch::Outcome::kInterrupted)) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw pyb::error_already_set();
    }
    if (!error.empty()) raise_error("LaunchError", pyb::make_tuple(error, launch::kExitFailure));
    pyb::object result = end.result ? to_python(launch::result_json(*end.result)) : pyb::none();
    return pyb::module_::import("continuum.results")
        .attr("_flight_or_raise")(end.exit_status, end.refusal, result, opt_.log, output_path_,
                                  pyb::cast(tmp_));
  }

 private:
  launch::Options opt_;
  std::shared_ptr<launch::TempDir> tmp_;
  std::string output_path_;
  int out_fd_ = -1;
  bool ended_ = false;
  bool stopped_ = false;  ///< stop() asked for the end
  std::unique_ptr<LaunchThread> thread_;
};

}  // namespace

void bind_flight(pyb::module_& m) {
  pyb::class_<launch::TempDir, std::shared_ptr<launch::TempDir>>(
      m, "_TempDir", "A temporary directory, removed when the last reference goes.")
      .def_property_readonly("path", &launch::TempDir::path);
  pyb::class_<Run>(m, "_Run", "A launched run of a team (Team.launch, Team.fly).")
      .def(pyb::init<const Team&, const std::optional<std::string>&, bool,
                     std::optional<std::uint64_t>, const std::string&, std::optional<double>,
                     const std::string&, std::optional<int>, std::optional<double>,
                     const std::vector<std::string>&, bool>(),
           arg("team"), arg("interface"), arg("realtime"), arg("seed"), arg("record"),
           arg("timeout"), arg("log"), arg("domain"), arg("startup_timeout"), arg("overrides"),
           arg("verbose"))
      .def_property_readonly("log", &Run::log, "The CSV log the monitor writes.")
      .def("wait", &Run::wait, arg("timeout_s"),
           "Waits up to timeout_s (the GIL released); True once the run has ended.")
      .def("stop", &Run::stop, "Asks the launcher to tear the team down (as a Ctrl-C does).")
      .def("finish", &Run::finish,
           "Waits for the end; the Flight, or LaunchError / KeyboardInterrupt.");
}

}  // namespace continuum::py

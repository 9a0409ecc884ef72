// Process management for continuum-launch, free of DDS so it can be tested
// with plain shell children: RAII child processes, their output captured
// through pipes and printed line by line with a prefix, an event loop that
// pumps output, reaps children and watches signals, and the domain lock.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace continuum::launch {

using Clock = std::chrono::steady_clock;

class SpawnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Owns one file descriptor; closes it on destruction.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& o) noexcept : fd_(o.release()) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) reset(o.release());
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int f = fd_;
    fd_ = -1;
    return f;
  }
  void reset(int fd = -1);

 private:
  int fd_ = -1;
};

/// "SIGSEGV" (or "signal 42" for a number without a name).
std::string signal_name(int sig);

/// How a process ended, from waitpid's status word.
struct ExitStatus {
  enum class Kind { kRunning, kExited, kSignaled };
  Kind kind = Kind::kRunning;
  int code = 0;    ///< exit status when kExited
  int signal = 0;  ///< terminating signal when kSignaled
  bool core_dumped = false;

  static ExitStatus from_wait_status(int status);
  static ExitStatus exited(int code) { return {Kind::kExited, code, 0, false}; }
  static ExitStatus signaled(int sig) { return {Kind::kSignaled, 0, sig, false}; }

  bool running() const { return kind == Kind::kRunning; }
  bool success() const { return kind == Kind::kExited && code == 0; }
  /// "running", "exited with status 1", "killed by SIGSEGV (core dumped)".
  std::string describe() const;
};

/// What an ended child used (wait4's rusage): CPU time and peak resident set.
struct Usage {
  double user_s = 0.0;
  double system_s = 0.0;
  long max_rss_kb = 0;
  long voluntary_switches = 0;    ///< waits for a resource (a sample, a lock): the wake-ups
  long involuntary_switches = 0;  ///< preemptions by the scheduler
  double cpu_s() const { return user_s + system_s; }
};

/// Where a child's stdout and stderr go.
enum class OutputMode {
  kPipe,     ///< captured and printed line by line with the child's prefix
  kInherit,  ///< the launcher's own stdout/stderr (e.g. a terminal for a live table)
};

struct SpawnOptions {
  std::string name;               ///< "sim", "agent 3": for messages and the "[name] " prefix
  std::vector<std::string> argv;  ///< argv[0] is the executable's path (no PATH search)
  std::vector<std::string> env;   ///< "KEY=VALUE" entries set on top of the launcher's environment
  OutputMode output = OutputMode::kPipe;
  /// Sent to the child when the thread that spawned it dies (PR_SET_PDEATHSIG),
  /// so a SIGKILLed launcher leaves no orphan; 0 disables.
  int death_signal = SIGTERM;
};

/// A child process. The destructor SIGKILLs and reaps a child that is still
/// running, so no code path leaves an orphan or a zombie behind.
class Child {
 public:
  /// fork + execve. Throws SpawnError, with errno's text, when the pipes cannot
  /// be made, fork fails, or the executable cannot be run (reported back from
  /// the child through a close-on-exec pipe, so a bad path fails here).
  static Child spawn(const SpawnOptions& options);

  Child(Child&& o) noexcept;
  Child& operator=(Child&& o) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  bool running() const { return status_.running(); }
  const ExitStatus& status() const { return status_; }
  /// Once it has ended and was reaped here; zero before.
  const Usage& usage() const { return usage_; }

  /// Reaps the child if it has ended (never blocks); true when it ended in this call.
  bool poll();
  /// kill(2) unless already reaped; false when it had already ended.
  bool signal(int sig);
  /// Becomes readable when the child ends (pidfd); -1 where pidfds are unavailable.
  int exit_fd() const { return pidfd_.get(); }
  /// Read ends of the captured stdout / stderr (-1 with OutputMode::kInherit).
  Fd& stdout_pipe() { return out_; }
  Fd& stderr_pipe() { return err_; }

 private:
  Child() = default;
  void kill_and_reap();

  std::string name_;
  pid_t pid_ = -1;
  ExitStatus status_;
  Usage usage_;
  Fd pidfd_, out_, err_;
};

/// Splits a byte stream into lines and prefixes each one. Complete lines are
/// returned at once; a partial line waits for its end (or for finish()), so a
/// line is never split by another child's output. A line longer than
/// `max_line` bytes is cut into pieces of that size, each printed as a line.
class LinePrefixer {
 public:
  explicit LinePrefixer(std::string prefix, std::size_t max_line = 64 * 1024);
  /// Appends data; returns the complete lines it finished, each "prefix...\n".
  std::string feed(std::string_view data);
  /// The pending partial line, terminated with '\n' (empty if none).
  std::string finish();
  bool pending() const { return !partial_.empty(); }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string prefix_;
  std::size_t max_line_;
  std::string partial_;
};

/// Writes all of `data` to fd in as few write(2) calls as the kernel allows;
/// retries on EINTR and partial writes. False on error (e.g. EPIPE).
bool write_all(int fd, std::string_view data);

/// Blocks the given signals for the whole process and receives them through a
/// signalfd instead of handlers. Must be made before any thread starts (the
/// mask is inherited by threads, e.g. Fast DDS's); children get an empty mask.
class SignalWatch {
 public:
  explicit SignalWatch(std::initializer_list<int> signals);
  ~SignalWatch();
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  int fd() const { return fd_.get(); }
  /// Signals received since the last call (never blocks).
  std::vector<int> take();

 private:
  Fd fd_;
  sigset_t previous_;
};

/// The children of one run and the loop that serves them.
class Team {
 public:
  /// out_fd / err_fd: where captured stdout / stderr lines go (the launcher
  /// sends both to stderr in --json mode).
  Team(int out_fd, int err_fd);
  ~Team();  // SIGKILLs and reaps every child still running
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  /// Spawns and registers a child; its output is pumped by step().
  Child& spawn(const SpawnOptions& options);
  std::vector<std::unique_ptr<Child>>& children() { return children_; }
  Child* find(const std::string& name);

  struct Events {
    std::vector<Child*> exited;  ///< children reaped in this step, in spawn order
    std::vector<int> signals;    ///< from the SignalWatch, if one was given
  };
  /// Waits up to `timeout` for output, a child's end or a signal, and handles
  /// what came: output is printed, ended children are reaped (their remaining
  /// buffered output is printed first, so a child's last words precede the
  /// news of its end).
  Events step(Clock::duration timeout, SignalWatch* signals = nullptr);

  /// Sends sig to every listed child still running.
  void signal(const std::vector<Child*>& which, int sig);
  /// Steps until every listed child has ended or `deadline`; SIGKILLs and reaps
  /// the rest. Returns the signals received meanwhile. `on_signal` may react to
  /// each (e.g. escalate a second Ctrl-C) and returns true to stop waiting early
  /// and kill at once.
  std::vector<int> wait_all(const std::vector<Child*>& which, Clock::time_point deadline,
                            SignalWatch* signals = nullptr,
                            const std::function<bool(int)>& on_signal = {});
  /// sig to every listed child, then wait_all with a deadline of now + grace.
  std::vector<int> stop(const std::vector<Child*>& which, int sig, Clock::duration grace,
                        SignalWatch* signals = nullptr,
                        const std::function<bool(int)>& on_signal = {});

  /// Prints a whole line (a '\n' is added) to the launcher's stderr stream, in
  /// the same order as the children's lines.
  void say(const std::string& line);

 private:
  struct Stream {
    Child* child;
    Fd* pipe;  // owned by the child
    int dest;
    LinePrefixer prefixer;
  };
  // Reads what is available from one stream; at EOF prints the partial line and closes it.
  void drain(Stream& s);
  void drain_child(const Child* c);

  int out_fd_, err_fd_;
  std::vector<std::unique_ptr<Child>> children_;
  std::vector<Stream> streams_;
};

/// An exclusive flock on <dir>/<id>.lock, held for the object's lifetime. The
/// lock file's descriptor is deliberately inherited by children (no
/// close-on-exec), so the domain stays taken until the last process of the team
/// is gone, even if the launcher itself was killed.
class DomainLock {
 public:
  static constexpr const char* kDefaultDir = "/tmp/continuum-domains";
  static constexpr int kFirstAuto = 1;
  static constexpr int kLastAuto = 232;

  /// Takes a free domain id in [first, last], trying them in a pseudo-random
  /// order seeded by `seed` (the launcher passes its pid). nullopt when every
  /// id is taken. Throws std::runtime_error if the directory cannot be made.
  static std::optional<DomainLock> acquire_any(std::uint64_t seed,
                                               const std::string& dir = kDefaultDir,
                                               int first = kFirstAuto, int last = kLastAuto);
  /// Takes exactly `id`, without waiting: nullopt if another process holds it.
  static std::optional<DomainLock> try_acquire(int id, const std::string& dir = kDefaultDir);

  int id() const { return id_; }
  const std::string& path() const { return path_; }

 private:
  DomainLock(int id, std::string path, Fd fd)
      : id_(id), path_(std::move(path)), fd_(std::move(fd)) {}
  int id_;
  std::string path_;
  Fd fd_;
};

/// The order acquire_any tries ids in: a permutation of [first, last].
std::vector<int> domain_probe_order(std::uint64_t seed, int first, int last);

/// A private directory (mode 0700) removed with its contents on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& stem = "continuum-launch");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace continuum::launch

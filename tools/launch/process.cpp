#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <random>
#include <utility>

namespace continuum::launch {

namespace {

Usage usage_from(const struct rusage& ru) {
  Usage u;
  u.user_s =
      static_cast<double>(ru.ru_utime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec);
  u.system_s =
      static_cast<double>(ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_stime.tv_usec);
  u.max_rss_kb = ru.ru_maxrss;  // kilobytes on Linux
  u.voluntary_switches = ru.ru_nvcsw;
  u.involuntary_switches = ru.ru_nivcsw;
  return u;
}

std::string errno_text(int e) { return std::strerror(e); }

// Signals whose disposition the launcher may have changed; children start clean.
constexpr int kResetSignals[] = {SIGINT, SIGTERM, SIGPIPE, SIGCHLD, SIGHUP, SIGQUIT};

// Reads at most this many chunks from one pipe per loop step, so one flooding
// child cannot starve the others (or the signal and exit checks).
constexpr int kReadsPerStep = 16;
constexpr std::size_t kReadChunk = 64 * 1024;

// Without pidfds a child's end does not wake poll(), so poll this often.
constexpr auto kNoPidfdPollPeriod = std::chrono::milliseconds(20);

void set_nonblocking(int fd) {
  const int flags = fcntl(fd, F_GETFL);
  if (flags >= 0) (void)fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

std::pair<Fd, Fd> make_pipe() {
  int p[2];
  if (pipe2(p, O_CLOEXEC) != 0) throw SpawnError("cannot create a pipe: " + errno_text(errno));
  return {Fd(p[0]), Fd(p[1])};
}

}  // namespace

void Fd::reset(int fd) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

std::string signal_name(int sig) {
  if (const char* abbrev = sigabbrev_np(sig)) return std::string("SIG") + abbrev;
  return "signal " + std::to_string(sig);
}

ExitStatus ExitStatus::from_wait_status(int status) {
  ExitStatus s;
  if (WIFEXITED(status)) {
    s.kind = Kind::kExited;
    s.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    s.kind = Kind::kSignaled;
    s.signal = WTERMSIG(status);
    s.core_dumped = WCOREDUMP(status);
  }
  return s;
}

std::string ExitStatus::describe() const {
  switch (kind) {
    case Kind::kRunning:
      return "running";
    case Kind::kExited:
      if (code < 0) return "ended with an unknown status";
      return "exited with status " + std::to_string(code);
    case Kind::kSignaled:
      return "killed by " + signal_name(signal) + (core_dumped ? " (core dumped)" : "");
  }
  return "unknown";
}

// ---------------------------------------------------------------------------

Child::Child(Child&& o) noexcept
    : name_(std::move(o.name_)),
      pid_(std::exchange(o.pid_, -1)),
      status_(std::exchange(o.status_, ExitStatus::exited(-1))),
      usage_(o.usage_),
      pidfd_(std::move(o.pidfd_)),
      out_(std::move(o.out_)),
      err_(std::move(o.err_)) {}

Child& Child::operator=(Child&& o) noexcept {
  if (this != &o) {
    kill_and_reap();
    name_ = std::move(o.name_);
    pid_ = std::exchange(o.pid_, -1);
    status_ = std::exchange(o.status_, ExitStatus::exited(-1));
    usage_ = o.usage_;
    pidfd_ = std::move(o.pidfd_);
    out_ = std::move(o.out_);
    err_ = std::move(o.err_);
  }
  return *this;
}

Child::~Child() { kill_and_reap(); }

void Child::kill_and_reap() {
  if (pid_ <= 0 || !status_.running()) return;
  ::kill(pid_, SIGKILL);
  int st = 0;
  struct rusage ru {};
  pid_t r;
  do {
    r = ::wait4(pid_, &st, 0, &ru);
  } while (r < 0 && errno == EINTR);
  status_ = r == pid_ ? ExitStatus::from_wait_status(st) : ExitStatus::exited(-1);
  if (r == pid_) usage_ = usage_from(ru);
}

Child Child::spawn(const SpawnOptions& o) {
  if (o.argv.empty()) throw SpawnError(o.name + ": empty command line");

  // Everything the child needs is built before fork(): between fork and exec
  // only async-signal-safe calls are allowed (the launcher has DDS threads).
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string_view kv(*e);
    const auto key = kv.substr(0, kv.find('='));
    const bool overridden = std::any_of(o.env.begin(), o.env.end(), [&](const std::string& s) {
      return s.size() > key.size() && s.compare(0, key.size(), key) == 0 && s[key.size()] == '=';
    });
    if (!overridden) env.emplace_back(kv);
  }
  env.insert(env.end(), o.env.begin(), o.env.end());
  std::vector<char*> envp, argv;
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = o.argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);

  Fd out_r, out_w, err_r, err_w;
  if (o.output == OutputMode::kPipe) {
    std::tie(out_r, out_w) = make_pipe();
    std::tie(err_r, err_w) = make_pipe();
  }
  auto [status_r, status_w] = make_pipe();

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw SpawnError("cannot fork for " + o.name + ": " + errno_text(errno));
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int sig : kResetSignals) sigaction(sig, &dfl, nullptr);
    if (o.death_signal != 0) {
      prctl(PR_SET_PDEATHSIG, o.death_signal);
      // The launcher may have died before prctl took effect.
      if (::getppid() != parent) _exit(127);
    }
    auto redirect = [](int from, int to) {
      if (from == to)
        fcntl(to, F_SETFD, 0);  // dup2 would leave close-on-exec set
      else
        dup2(from, to);
    };
    if (o.output == OutputMode::kPipe) {
      redirect(out_w.get(), STDOUT_FILENO);
      redirect(err_w.get(), STDERR_FILENO);
    }
    execve(argv[0], argv.data(), envp.data());
    const int e = errno;
    (void)!::write(status_w.get(), &e, sizeof e);
    _exit(127);
  }

  out_w.reset();
  err_w.reset();
  status_w.reset();
  int child_errno = 0;
  ssize_t n;
  do {
    n = ::read(status_r.get(), &child_errno, sizeof child_errno);
  } while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    int st = 0;
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    throw SpawnError("cannot run " + o.argv[0] + " (" + o.name + "): " + errno_text(child_errno));
  }

  Child c;
  c.name_ = o.name;
  c.pid_ = pid;
  c.status_ = ExitStatus{};
  c.pidfd_.reset(static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)));
  c.out_ = std::move(out_r);
  c.err_ = std::move(err_r);
  if (c.out_.valid()) set_nonblocking(c.out_.get());
  if (c.err_.valid()) set_nonblocking(c.err_.get());
  return c;
}

bool Child::poll() {
  if (pid_ <= 0 || !status_.running()) return false;
  int st = 0;
  struct rusage ru {};
  const pid_t r = ::wait4(pid_, &st, WNOHANG, &ru);
  if (r == 0) return false;
  if (r == pid_) {
    status_ = ExitStatus::from_wait_status(st);
    usage_ = usage_from(ru);
  } else if (errno == EINTR) {
    return false;
  } else {
    status_ = ExitStatus::exited(-1);  // reaped elsewhere: nothing more to learn
  }
  pidfd_.reset();
  return true;
}

bool Child::signal(int sig) {
  if (pid_ <= 0 || !status_.running()) return false;
  // Not yet reaped, so the pid cannot have been reused.
  return ::kill(pid_, sig) == 0;
}

// ---------------------------------------------------------------------------

LinePrefixer::LinePrefixer(std::string prefix, std::size_t max_line)
    : prefix_(std::move(prefix)), max_line_(std::max<std::size_t>(max_line, 1)) {}

std::string LinePrefixer::feed(std::string_view data) {
  std::string out;
  std::size_t start = 0;
  for (std::size_t nl; (nl = data.find('\n', start)) != std::string_view::npos; start = nl + 1) {
    out += prefix_;
    out += partial_;
    out.append(data.substr(start, nl - start));
    out += '\n';
    partial_.clear();
  }
  partial_.append(data.substr(start));
  // A "line" that never ends must not hold memory (or the output) forever.
  while (partial_.size() >= max_line_) {
    out += prefix_;
    out.append(partial_, 0, max_line_);
    out += '\n';
    partial_.erase(0, max_line_);
  }
  return out;
}

std::string LinePrefixer::finish() {
  if (partial_.empty()) return {};
  std::string out = prefix_ + partial_ + '\n';
  partial_.clear();
  return out;
}

bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, -1);
        continue;
      }
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// ---------------------------------------------------------------------------

SignalWatch::SignalWatch(std::initializer_list<int> signals) {
  sigset_t set;
  sigemptyset(&set);
  for (int s : signals) sigaddset(&set, s);
  if (pthread_sigmask(SIG_BLOCK, &set, &previous_) != 0)
    throw std::runtime_error("cannot block signals");
  fd_.reset(signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK));
  if (!fd_.valid()) throw std::runtime_error("cannot create a signalfd: " + errno_text(errno));
}

SignalWatch::~SignalWatch() {
  (void)take();  // what is pending is ours, not a late default action
  fd_.reset();
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

std::vector<int> SignalWatch::take() {
  std::vector<int> got;
  signalfd_siginfo info;
  while (::read(fd_.get(), &info, sizeof info) == static_cast<ssize_t>(sizeof info))
    got.push_back(static_cast<int>(info.ssi_signo));
  return got;
}

// ---------------------------------------------------------------------------

Team::Team(int out_fd, int err_fd) : out_fd_(out_fd), err_fd_(err_fd) {}

Team::~Team() {
  for (auto& c : children_) c->signal(SIGKILL);
  streams_.clear();
  children_.clear();  // each Child reaps itself
}

Child& Team::spawn(const SpawnOptions& options) {
  children_.push_back(std::make_unique<Child>(Child::spawn(options)));
  Child* c = children_.back().get();
  const std::string prefix = "[" + c->name() + "] ";
  if (c->stdout_pipe().valid())
    streams_.push_back({c, &c->stdout_pipe(), out_fd_, LinePrefixer(prefix)});
  if (c->stderr_pipe().valid())
    streams_.push_back({c, &c->stderr_pipe(), err_fd_, LinePrefixer(prefix)});
  return *c;
}

Child* Team::find(const std::string& name) {
  for (auto& c : children_)
    if (c->name() == name) return c.get();
  return nullptr;
}

void Team::drain(Stream& s) {
  char buf[kReadChunk];
  for (int i = 0; i < kReadsPerStep && s.pipe->valid(); ++i) {
    const ssize_t n = ::read(s.pipe->get(), buf, sizeof buf);
    if (n > 0) {
      // Output we cannot deliver (closed stdout) is dropped, but still read so
      // that the child never blocks on a full pipe.
      (void)write_all(s.dest, s.prefixer.feed(std::string_view(buf, static_cast<std::size_t>(n))));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    (void)write_all(s.dest, s.prefixer.finish());
    s.pipe->reset();
  }
}

void Team::drain_child(const Child* c) {
  for (auto& s : streams_)
    if (s.child == c) drain(s);
}

Team::Events Team::step(Clock::duration timeout, SignalWatch* signals) {
  std::vector<pollfd> fds;
  std::vector<Stream*> stream_at;
  for (auto& s : streams_)
    if (s.pipe->valid()) {
      fds.push_back({s.pipe->get(), POLLIN, 0});
      stream_at.push_back(&s);
    }
  bool missing_pidfd = false;
  for (auto& c : children_) {
    if (!c->running()) continue;
    if (c->exit_fd() >= 0)
      fds.push_back({c->exit_fd(), POLLIN, 0});
    else
      missing_pidfd = true;
  }
  const std::size_t signal_index = fds.size();
  if (signals) fds.push_back({signals->fd(), POLLIN, 0});

  if (timeout < Clock::duration::zero()) timeout = Clock::duration::zero();
  if (missing_pidfd) timeout = std::min<Clock::duration>(timeout, kNoPidfdPollPeriod);
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(timeout).count();
  const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(ms));

  Events ev;
  if (ready > 0) {
    for (std::size_t i = 0; i < stream_at.size(); ++i)
      if (fds[i].revents != 0) drain(*stream_at[i]);
    if (signals && fds[signal_index].revents != 0) ev.signals = signals->take();
  }
  // waitpid is cheap and catches every end, with or without pidfds.
  for (auto& c : children_)
    if (c->poll()) {
      drain_child(c.get());
      ev.exited.push_back(c.get());
    }
  return ev;
}

void Team::signal(const std::vector<Child*>& which, int sig) {
  for (Child* c : which) c->signal(sig);
}

std::vector<int> Team::wait_all(const std::vector<Child*>& which, Clock::time_point deadline,
                                SignalWatch* signals, const std::function<bool(int)>& on_signal) {
  std::vector<int> got;
  auto any_running = [&] {
    return std::any_of(which.begin(), which.end(), [](Child* c) { return c->running(); });
  };
  bool hurry = false;
  while (any_running() && !hurry) {
    const auto now = Clock::now();
    if (now >= deadline) break;
    auto ev =
        step(std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(100)), signals);
    for (int s : ev.signals) {
      got.push_back(s);
      if (on_signal && on_signal(s)) hurry = true;
    }
  }
  if (any_running()) {
    signal(which, SIGKILL);
    while (any_running()) (void)step(std::chrono::milliseconds(50), nullptr);
  }
  return got;
}

std::vector<int> Team::stop(const std::vector<Child*>& which, int sig, Clock::duration grace,
                            SignalWatch* signals, const std::function<bool(int)>& on_signal) {
  signal(which, sig);
  return wait_all(which, Clock::now() + grace, signals, on_signal);
}

void Team::say(const std::string& line) { (void)write_all(err_fd_, line + "\n"); }

// ---------------------------------------------------------------------------

std::vector<int> domain_probe_order(std::uint64_t seed, int first, int last) {
  std::vector<int> ids;
  if (last < first) return ids;
  ids.resize(static_cast<std::size_t>(last - first + 1));
  std::iota(ids.begin(), ids.end(), first);
  std::mt19937_64 rng(seed);
  std::shuffle(ids.begin(), ids.end(), rng);
  return ids;
}

std::optional<DomainLock> DomainLock::try_acquire(int id, const std::string& dir) {
  if (::mkdir(dir.c_str(), 0777) == 0) {
    // Shared by every user of the machine, like /tmp itself.
    ::chmod(dir.c_str(), 01777);
  } else if (errno != EEXIST) {
    throw std::runtime_error("cannot create " + dir + ": " + errno_text(errno));
  }
  const std::string path = dir + "/" + std::to_string(id) + ".lock";
  // No O_CLOEXEC: children inherit the lock (see the class comment). Read-only
  // suffices for flock and works on another user's lock file.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CREAT, 0666));
  if (!fd.valid()) throw std::runtime_error("cannot open " + path + ": " + errno_text(errno));
  int r;
  do {
    r = ::flock(fd.get(), LOCK_EX | LOCK_NB);
  } while (r != 0 && errno == EINTR);
  if (r != 0) {
    if (errno == EWOULDBLOCK) return std::nullopt;
    throw std::runtime_error("cannot lock " + path + ": " + errno_text(errno));
  }
  return DomainLock(id, path, std::move(fd));
}

std::optional<DomainLock> DomainLock::acquire_any(std::uint64_t seed, const std::string& dir,
                                                  int first, int last) {
  for (int id : domain_probe_order(seed, first, last))
    if (auto lock = try_acquire(id, dir)) return lock;
  return std::nullopt;
}

// ---------------------------------------------------------------------------

TempDir::TempDir(const std::string& stem) {
  const char* base = std::getenv("TMPDIR");
  std::string templ = std::string(base && *base ? base : "/tmp") + "/" + stem + "-XXXXXX";
  if (!::mkdtemp(templ.data()))
    throw std::runtime_error("cannot create a temporary directory " + templ + ": " +
                             errno_text(errno));
  path_ = templ;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace continuum::launch

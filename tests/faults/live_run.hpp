// continuum-launch run as a child whose output is read while it runs, each
// line stamped with the wall time it arrived: a test can wait for a line,
// find a team process by its command line and kill it, and time the reaction.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace continuum::faults_test {

using WallClock = std::chrono::steady_clock;

class LiveRun {
 public:
  explicit LiveRun(const std::vector<std::string>& argv) {
    int out[2], err[2];
    if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0)
      throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      ::dup2(err[1], 2);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    ::close(out[1]);
    ::close(err[1]);
    reader_ = std::thread([this, o = out[0], e = err[0]] { read(o, e); });
  }
  ~LiveRun() {
    if (!status_) {
      ::kill(pid_, SIGKILL);
      finish(30.0);
    }
    if (reader_.joinable()) reader_.join();
  }
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  pid_t pid() const { return pid_; }

  /// Wall time the first stderr line containing `what` arrived (waits up to timeout_s).
  std::optional<WallClock::time_point> wait_line(const std::string& what, double timeout_s) {
    std::unique_lock<std::mutex> lock(m_);
    std::optional<WallClock::time_point> at;
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      for (const auto& [t, line] : lines_)
        if (line.find(what) != std::string::npos) {
          at = t;
          return true;
        }
      return closed_;
    });
    return at;
  }

  /// Pid of the launcher's child whose command line holds `words` one after
  /// the other ({"--id", "5"}: not any "--id" and any "5", which a domain id
  /// of 5 would also give).
  std::optional<pid_t> child(const std::vector<std::string>& words) const {
    for (const auto& [c, args] : children()) {
      const auto at = std::search(args.begin(), args.end(), words.begin(), words.end());
      if (!words.empty() && at != args.end()) return c;
    }
    return std::nullopt;
  }

  /// The launcher's children now, each with its command line.
  std::vector<std::pair<pid_t, std::vector<std::string>>> children() const {
    std::vector<std::pair<pid_t, std::vector<std::string>>> out;
    std::ifstream in("/proc/" + std::to_string(pid_) + "/task/" + std::to_string(pid_) +
                     "/children");
    pid_t c = 0;
    while (in >> c) {
      std::ifstream cl("/proc/" + std::to_string(c) + "/cmdline");
      std::stringstream ss;
      ss << cl.rdbuf();
      std::vector<std::string> args;
      std::string a;
      while (std::getline(ss, a, '\0')) args.push_back(a);
      out.emplace_back(c, std::move(args));
    }
    return out;
  }

  /// Exit status (128 + signal), or -1 after timeout_s.
  int finish(double timeout_s) {
    if (status_) return *status_;
    const auto end = WallClock::now() + std::chrono::duration<double>(timeout_s);
    while (WallClock::now() < end) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        if (reader_.joinable()) reader_.join();
        return *status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

  std::string out() const {
    std::lock_guard<std::mutex> lock(m_);
    return out_;
  }
  std::string err() const {
    std::lock_guard<std::mutex> lock(m_);
    std::string s;
    for (const auto& [t, line] : lines_) s += line + "\n";
    return s;
  }

 private:
  void read(int out_fd, int err_fd) {
    pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
    int open = 2;
    std::string partial;
    char buf[4096];
    while (open > 0) {
      if (::poll(fds, 2, 200) <= 0) continue;
      for (int i = 0; i < 2; ++i) {
        if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP))) continue;
        const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
        if (n <= 0) {
          ::close(fds[i].fd);
          fds[i].fd = -1;
          --open;
          continue;
        }
        std::lock_guard<std::mutex> lock(m_);
        if (i == 0) {
          out_.append(buf, static_cast<std::size_t>(n));
          continue;
        }
        partial.append(buf, static_cast<std::size_t>(n));
        std::size_t nl;
        while ((nl = partial.find('\n')) != std::string::npos) {
          lines_.emplace_back(WallClock::now(), partial.substr(0, nl));
          partial.erase(0, nl + 1);
        }
        cv_.notify_all();
      }
    }
    std::lock_guard<std::mutex> lock(m_);
    if (!partial.empty()) lines_.emplace_back(WallClock::now(), partial);
    closed_ = true;
    cv_.notify_all();
  }

  pid_t pid_ = -1;
  std::optional<int> status_;
  std::thread reader_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::pair<WallClock::time_point, std::string>> lines_;
  std::string out_;
  bool closed_ = false;
};

}  // namespace continuum::faults_test

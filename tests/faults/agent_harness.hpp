// Plays the simulator, teammates and launcher for real continuum-agent and
// continuum-monitor processes over DDS, so a test can feed them exactly the
// samples it wants (hostile ones included) and watch how they react.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "continuum.h"
#include "continuum/config.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/dds/topics.hpp"
#include "continuumPubSubTypes.h"
#include "process.hpp"

namespace continuum::faults_test {

namespace cdds = continuum::dds;
namespace fs = std::filesystem;
namespace cl = continuum::launch;

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

/// A child process with its stderr in a file; SIGKILLed if still running at the end.
class Proc {
 public:
  Proc(const std::vector<std::string>& argv, const std::string& err_file) : err_(err_file) {
    pid_ = ::fork();
    if (pid_ == 0) {
      std::FILE* e = std::freopen(err_file.c_str(), "w", stderr);
      (void)e;
      std::FILE* o = std::freopen("/dev/null", "w", stdout);
      (void)o;
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Proc() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  Proc(const Proc&) = delete;
  Proc& operator=(const Proc&) = delete;

  /// Exit status, 128 + signal, or -1 if still running after timeout_s.
  int wait(double timeout_s) {
    if (status_) return *status_;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return *status_;
      }
      if (std::chrono::steady_clock::now() > end) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void signal(int sig) { ::kill(pid_, sig); }
  std::string err() const { return slurp(err_); }

 private:
  pid_t pid_ = -1;
  std::string err_;
  std::optional<int> status_;
};

/// A private DDS domain (the launcher's lock scheme), the localhost profile
/// and a scratch directory.
class DdsFixture {
 public:
  DdsFixture() {
    lock_ = cl::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()) * 7919u);
    if (!lock_) throw std::runtime_error("no free DDS domain");
    ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE",
             (std::string(CONTINUUM_SOURCE_DIR) + "/config/dds_localhost.xml").c_str(), 1);
    dir_ = fs::temp_directory_path() /
           ("continuum_faults_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    fs::create_directories(dir_);
    participant_ = std::make_unique<cdds::Participant>(lock_->id(), "test-faults");
  }
  ~DdsFixture() {
    participant_.reset();
    fs::remove_all(dir_);
  }
  int domain() const { return lock_->id(); }
  cdds::Participant& participant() { return *participant_; }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// config/five_agent.yaml with `edits` appended as --set-like YAML overrides,
  /// written as a file of its own (so two configs differ only in those values).
  std::string config(const std::string& name, const std::vector<std::string>& overrides) {
    const auto root =
        yaml::load_file(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml", overrides);
    const std::string p = path(name);
    std::ofstream(p) << canonical_yaml(root);
    return p;
  }

  std::string bin(const std::string& name) const {
    return std::string(CONTINUUM_BIN_DIR) + "/" + name;
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::optional<cl::DomainLock> lock_;
  fs::path dir_;
  std::unique_ptr<cdds::Participant> participant_;
};

template <class W>
inline bool wait_matched(const W& w, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (w.matched() == 0) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline msg::Vec3 v3(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

}  // namespace continuum::faults_test

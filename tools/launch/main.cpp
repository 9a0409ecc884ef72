// continuum-launch: starts a team (sim, agents, monitor), sends the
// MissionCommand, waits for the monitor's verdict and tears everything down.
// Exit statuses and the flow are described in docs/launch.md. This file only
// parses and dispatches: the checks and the run are launch_team.hpp's.
#include <csignal>
#include <iostream>
#include <memory>

#include "continuum/config.hpp"
#include "launch_team.hpp"
#include "launcher.hpp"
#include "preflight.hpp"
#include "process.hpp"

namespace cl = continuum::launch;

namespace {

int refuse(const cl::Refusal& r) {
  std::cerr << "continuum-launch: " << r.message << "\n";
  return r.exit_status;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread exists (Fast DDS makes many): every thread inherits the
  // mask, so these signals reach us only through the signalfd.
  std::unique_ptr<cl::SignalWatch> signals;
  try {
    signals =
        std::make_unique<cl::SignalWatch>(std::initializer_list<int>{SIGINT, SIGTERM, SIGHUP});
  } catch (const std::exception& e) {
    return refuse({e.what(), cl::kExitFailure});
  }
  std::signal(SIGPIPE, SIG_IGN);  // a closed stdout must not kill us before the teardown

  int exit_code = 0;
  auto opt = cl::parse_options(argc, argv, exit_code);
  if (!opt) return exit_code;
  continuum::TeamConfig cfg;
  try {
    cfg = continuum::load_team_config(opt->config, opt->sets);
  } catch (const continuum::yaml::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return cl::kExitBadInput;
  }

  if (const std::string bad = cl::check_fault_options(*opt, cfg); !bad.empty()) {
    std::cerr << "continuum-launch: " << bad << "\n";
    return cl::kExitBadInput;
  }
  const cl::LaunchEnd end = cl::launch_team(*opt, std::move(cfg), *signals);
  if (!end.refusal.empty()) std::cerr << "continuum-launch: " << end.refusal << "\n";
  if (end.result && opt->json) std::cout << cl::result_json(*end.result).dump(2) << std::endl;
  return end.exit_status;
}

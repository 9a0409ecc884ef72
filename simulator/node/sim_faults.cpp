// SimNode's injected faults and the launcher's evidence (sim_node.hpp,
// fault_link.hpp): what the node does with what FaultLink hears and holds.
#include <chrono>
#include <cstdio>

#include "sim_node.hpp"

namespace continuum::sim {

namespace {

std::chrono::steady_clock::time_point wall_at(double t_s) {
  using Clock = std::chrono::steady_clock;
  return Clock::time_point(
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s)));
}

}  // namespace

void SimNode::make_fault_link() {
  if (opt_.faults.empty() && !opt_.launcher_evidence) return;
  if (opt_.launcher_evidence) round_.trust_evidence();
  faults_ = std::make_unique<FaultLink>(
      participant_, opt_.faults, opt_.time_mode, opt_.lockstep_timeout_s,
      [this](int id) { on_agent_gone(id); },
      [this] {
        std::lock_guard<std::mutex> lock(mutex_);
        cv_.notify_all();
      });
}

void SimNode::on_agent_gone(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < vehicles_.size(); ++i)
    if (vehicles_[i].id == id && round_.exited(i, now_s())) cv_.notify_all();
}

bool SimNode::hold_for_faults(const std::atomic<bool>& stop) {
  const double t = world_.time_s();
  for (const FaultHold::Due& d : faults_->due(world_.tick(), t, now_s())) {
    const std::string spec = to_spec(d.fault);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.faults.push_back({spec, world_.tick(), t});
    }
    std::fprintf(stderr, "continuum-sim: fault %s due at tick %llu (t = %.4f s)%s\n", spec.c_str(),
                 static_cast<unsigned long long>(world_.tick()), t,
                 launcher_acts(d.fault.kind) && !realtime() ? ": holding for the launcher" : "");
    if (d.fault.kind == FaultKind::kMocapLoss) world_.cut_mocap(d.fault.agent);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const FaultHold::State s = faults_->state(now_s());
    if (s == FaultHold::State::kFree || stop.load()) return true;
    if (s == FaultHold::State::kTimedOut) {
      stats_.fault_hold_timed_out = true;
      std::fprintf(stderr,
                   "continuum-sim: the launcher did not say it acted on the fault due at t = %.4f "
                   "s within %.3f s (wall clock); stopping\n",
                   t, opt_.lockstep_timeout_s);
      return false;
    }
    cv_.wait_until(lock,
                   std::min(wall_at(faults_->hold_until_s()) + std::chrono::milliseconds(1),
                            std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
  }
}

}  // namespace continuum::sim

#include "continuum/fault_schedule.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

namespace continuum {

namespace {

struct Named {
  const char* name;
  FaultKind kind;
};
constexpr Named kKinds[] = {{"kill", FaultKind::kKill},
                            {"stop", FaultKind::kStop},
                            {"mocap-loss", FaultKind::kMocapLoss},
                            {"link-cut", FaultKind::kLinkCut},
                            {"sim-kill", FaultKind::kSimKill}};

[[noreturn]] void bad(const std::string& spec, const std::string& why) {
  throw FaultSpecError("--fault " + spec + ": " + why +
                       " (expected KIND@T[:AGENT], KIND one of kill, stop, mocap-loss, link-cut, "
                       "sim-kill, T the simulated time in s, AGENT an agent id; sim-kill takes "
                       "none)");
}

}  // namespace

const char* to_string(FaultKind k) {
  for (const Named& n : kKinds)
    if (n.kind == k) return n.name;
  return "kill";
}

std::string to_spec(const Fault& f) {
  std::ostringstream os;
  os.precision(17);
  os << to_string(f.kind) << "@" << f.at_s;
  if (f.kind != FaultKind::kSimKill) os << ":" << f.agent;
  return os.str();
}

Fault parse_fault(const std::string& spec) {
  const auto at = spec.find('@');
  if (at == std::string::npos) bad(spec, "no '@'");
  const std::string kind = spec.substr(0, at);
  Fault f;
  const Named* named = nullptr;
  for (const Named& n : kKinds)
    if (kind == n.name) named = &n;
  if (!named) bad(spec, "unknown kind '" + kind + "'");
  f.kind = named->kind;
  const std::string rest = spec.substr(at + 1);
  const auto colon = rest.find(':');
  const std::string time = rest.substr(0, colon);
  if (time.empty()) bad(spec, "no time");
  char* end = nullptr;
  errno = 0;
  f.at_s = std::strtod(time.c_str(), &end);
  if (*end != '\0' || errno != 0 || !std::isfinite(f.at_s) || f.at_s < 0.0)
    bad(spec, "'" + time + "' is not a finite time >= 0");
  if (f.kind == FaultKind::kSimKill) {
    if (colon != std::string::npos) bad(spec, "sim-kill strikes the simulator, not an agent");
    return f;
  }
  if (colon == std::string::npos) bad(spec, std::string(named->name) + " needs an agent");
  const std::string agent = rest.substr(colon + 1);
  errno = 0;
  const long id = agent.empty() ? 0 : std::strtol(agent.c_str(), &end, 10);
  if (agent.empty() || *end != '\0' || errno != 0 || id <= 0 || id > 1000000)
    bad(spec, "'" + agent + "' is not an agent id");
  f.agent = static_cast<int>(id);
  return f;
}

std::string check_faults(const std::vector<Fault>& faults, const std::vector<int>& agent_ids) {
  const std::set<int> ids(agent_ids.begin(), agent_ids.end());
  std::set<int> struck, cut;
  bool sim_kill = false;
  for (const Fault& f : faults) {
    const std::string spec = "--fault " + to_spec(f) + ": ";
    if (f.kind == FaultKind::kSimKill) {
      if (sim_kill) return spec + "the simulator can be killed once only";
      sim_kill = true;
      continue;
    }
    if (!ids.count(f.agent)) return spec + "the team has no agent " + std::to_string(f.agent);
    if (f.kind == FaultKind::kKill || f.kind == FaultKind::kStop) {
      if (!struck.insert(f.agent).second)
        return spec + "agent " + std::to_string(f.agent) + " is killed or stopped twice";
    }
    if (f.kind == FaultKind::kLinkCut && !cut.insert(f.agent).second)
      return spec + "agent " + std::to_string(f.agent) + "'s link is cut twice";
  }
  return {};
}

FaultHold::FaultHold(std::vector<Fault> faults, TimeMode mode, double ack_timeout_s)
    : faults_(std::move(faults)), mode_(mode), timeout_s_(ack_timeout_s) {
  if (!(ack_timeout_s > 0.0))
    throw std::invalid_argument("fault hold: the timeout must be a positive time");
  std::stable_sort(faults_.begin(), faults_.end(),
                   [](const Fault& a, const Fault& b) { return a.at_s < b.at_s; });
}

std::vector<FaultHold::Due> FaultHold::due(double t_s, double now_s) {
  std::vector<Due> out;
  while (next_ < faults_.size() && faults_[next_].at_s <= t_s) {
    const auto seq = static_cast<std::uint32_t>(next_ + 1);
    const Fault& f = faults_[next_++];
    out.push_back({seq, f});
    if (mode_ == TimeMode::kLockstep && launcher_acts(f.kind) &&
        std::find(acked_.begin(), acked_.end(), seq) == acked_.end()) {
      if (waiting_.empty()) hold_since_s_ = now_s;
      waiting_.push_back(seq);
    }
  }
  return out;
}

FaultHold::State FaultHold::state(double now_s) const {
  if (waiting_.empty()) return State::kFree;
  return now_s > hold_since_s_ + timeout_s_ ? State::kTimedOut : State::kHeld;
}

bool FaultHold::acked(std::uint32_t seq) {
  if (seq == 0 || seq > faults_.size()) return false;
  if (std::find(acked_.begin(), acked_.end(), seq) != acked_.end()) return false;
  acked_.push_back(seq);
  const auto it = std::find(waiting_.begin(), waiting_.end(), seq);
  if (it == waiting_.end()) return false;
  waiting_.erase(it);
  return waiting_.empty();
}

}  // namespace continuum

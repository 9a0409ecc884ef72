#include "monitor_node.hpp"

#include "continuum/dds/deadlines.hpp"
#include "continuum/dds/topics.hpp"
#include "continuum/node/convert_roles.hpp"

namespace continuum::monitor {

namespace cdds = continuum::dds;

namespace {
double wall_s(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
}  // namespace

MonitorNode::MonitorNode(int domain, const std::vector<int>& ids, bool subscribe_truth,
                         const TeamConfig& cfg, const std::string& security_dir,
                         Recording* recording)
    // The monitor does not know the mode; a stall is not a death, so it
    // confirms a loss as in lockstep.
    : limits_(health_limits(cfg.faults, TimeMode::kLockstep)),
      recording_(recording),
      participant_(domain, "continuum-monitor", security_dir) {
  const double state_deadline = cdds::state_deadline_s(cfg);
  // One reader per agent topic: per-vehicle topics are the design (topics.hpp).
  for (int id : ids) {
    const std::size_t index = states_.size();
    alive_.push_back(std::make_unique<cdds::AliveWatch>(
        participant_, cdds::topics::alive(id), cfg.faults.liveliness_lease_s,
        [this, index](bool alive) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (alive)
            tokens_.erase(index);
          else
            tokens_.try_emplace(index, limits_.confirm_s)
                .first->second.lost(wall_s(std::chrono::steady_clock::now()));
        }));
    cdds::Watch watch{state_deadline, [this, id] {
                        std::lock_guard<std::mutex> lock(mutex_);
                        ++deadline_misses_[id];
                      }};
    states_.push_back(std::make_unique<StateReader>(
        participant_, cdds::topics::state(id), cdds::Qos::kLossless,
        [this, id, index](const msg::AgentState& m) {
          if (recording_) recording_->tap(m);
          const StateFrame f = cdds::state_frame_from_msg(m, id);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            inbox_.states.push_back(f);
            last_state_[index] = std::chrono::steady_clock::now();
            last_stamp_[index] = std::max(last_stamp_[index], f.stamp_s);
          }
          cv_.notify_one();
        },
        watch));
    ids_.push_back(id);
  }
  if (subscribe_truth) {
    truth_ = std::make_unique<TruthReader>(
        participant_, cdds::topics::ground_truth(), cdds::Qos::kLossless,
        [this](const msg::GroundTruth& m) {
          if (recording_) recording_->tap(m);
          TruthFrame f = cdds::truth_frame_from_msg(m);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            inbox_.truths.push_back(std::move(f));
          }
          cv_.notify_one();
        },
        cdds::Watch{state_deadline, {}});
  }
  mission_ =
      std::make_unique<MissionReader>(participant_, cdds::topics::mission(), cdds::Qos::kLatched,
                                      [this](const msg::MissionCommand& m) {
                                        if (recording_) recording_->tap(m);
                                        const MissionFrame f = cdds::mission_frame_from_msg(m);
                                        {
                                          std::lock_guard<std::mutex> lock(mutex_);
                                          inbox_.missions.push_back(f);
                                        }
                                        cv_.notify_one();
                                      });
  // A secured monitor is granted only the topics above (dds::monitor_grant).
  if (recording_ && security_dir.empty())
    taps_ = std::make_unique<StreamTaps>(participant_, cfg, ids, *recording_);
}

Inbox MonitorNode::take(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [this] { return !inbox_.empty(); });
  Inbox out;
  std::swap(out, inbox_);
  return out;
}

std::vector<int> MonitorNode::take_lost() {
  std::vector<int> out;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  double newest = -1.0;
  for (const auto& [index, stamp] : last_stamp_) newest = std::max(newest, stamp);
  for (auto it = tokens_.begin(); it != tokens_.end();) {
    const auto stamp = last_stamp_.find(it->first);
    const double lag = newest - (stamp == last_stamp_.end() ? 0.0 : stamp->second);
    // Dead by its token, but still keeping pace with the team: late
    // assertions of a loaded process; asked again on the next turn.
    if (!it->second.dead(wall_s(now)) || !token_loss_stands(limits_, lag)) {
      ++it;
      continue;
    }
    if (alive_[it->first]->matched() > 0 && reported_.insert(it->first).second)
      out.push_back(ids_[it->first]);
    it = tokens_.erase(it);
  }
  // Silence while the team goes on: in lockstep nothing moves unless every
  // live vehicle answers, so an agent silent while its teammates' states move
  // on is gone (the simulator has cut its motors).
  for (const auto& [index, at] : last_state_)
    if (silent_while_team_goes_on(limits_, std::chrono::duration<double>(now - at).count(),
                                  newest - last_stamp_[index]) &&
        reported_.insert(index).second)
      out.push_back(ids_[index]);
  return out;
}

std::map<int, std::uint64_t> MonitorNode::take_deadline_misses() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<int, std::uint64_t> out;
  std::swap(out, deadline_misses_);
  return out;
}

std::uint64_t MonitorNode::samples_lost() const {
  std::uint64_t n = truth_ ? truth_->samples_lost() : 0;
  for (const auto& r : states_) n += r->samples_lost();
  return n;
}

std::vector<std::string> MonitorNode::unmatched() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < states_.size(); ++i)
    if (states_[i]->matched() == 0) out.push_back("agent " + std::to_string(ids_[i]) + "'s state");
  if (truth_ && truth_->matched() == 0) out.push_back("the ground truth");
  return out;
}

bool MonitorNode::all_matched() const { return unmatched().empty(); }

}  // namespace continuum::monitor

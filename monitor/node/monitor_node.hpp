// The DDS side of continuum-monitor: one participant, one reader per agent's
// state topic, the ground truth and the mission command. Readers convert each
// sample to the library's frames and queue it; the main thread drains the
// queue into a monitor::Session, so the library never runs in DDS threads.
// When an agent is taken for lost is TokenHealth and silent_while_team_goes_on
// (peer_health.hpp).
//
// Topics (docs/topics.md), with their QoS preset (dds::Qos):
//   reads continuum/agent/<id>/state   kLossless (state DEADLINE), per agent
//         continuum/agent/<id>/alive   each agent's token
//         continuum/sim/ground_truth   kLossless (state DEADLINE), unless --no-truth
//         continuum/mission            kLatched
//   writes nothing
// With a Recording (--record, --foxglove), every sample these readers take is also
// handed to it, and StreamTaps reads the lockstep streams (recording.hpp).
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "continuum.h"
#include "continuum/config.hpp"
#include "continuum/dds/alive.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/monitor/session.hpp"
#include "continuum/peer_health.hpp"
#include "continuumPubSubTypes.h"
#include "recording.hpp"

namespace continuum::monitor {

struct Inbox {
  std::vector<StateFrame> states;
  std::vector<TruthFrame> truths;
  std::vector<MissionFrame> missions;
  bool empty() const { return states.empty() && truths.empty() && missions.empty(); }
};

class MonitorNode {
 public:
  /// subscribe_truth false: no ground-truth reader at all (--no-truth).
  /// cfg: the agents' liveliness lease and the streams' deadlines.
  /// `security_dir`: the DDS Security identity (empty: none).
  /// `recording`: where every sample also goes (none: nullptr); it must
  /// outlive the node.
  MonitorNode(int domain, const std::vector<int>& ids, bool subscribe_truth, const TeamConfig& cfg,
              const std::string& security_dir = {}, Recording* recording = nullptr);
  MonitorNode(const MonitorNode&) = delete;
  MonitorNode& operator=(const MonitorNode&) = delete;

  /// Waits up to `timeout` for a frame, then hands over everything queued.
  Inbox take(std::chrono::milliseconds timeout);

  /// Every agent's state reader (and the ground-truth reader, if any) has
  /// matched a writer: from now on no sample of the team is missed.
  bool all_matched() const;
  /// What has not matched yet: "agent <id>'s state" per agent, and "the
  /// ground truth" (for the monitor's wait message).
  std::vector<std::string> unmatched() const;

  /// Secured: peers whose handshake has been pending longer than `after_s`
  /// (dds::Participant::stalled_handshakes).
  std::vector<Handshakes::Stalled> stalled_handshakes(double after_s) const {
    return participant_.stalled_handshakes(after_s);
  }

  /// Samples the writers of states and ground truth dropped before this
  /// monitor had them (it was more than their history behind).
  std::uint64_t samples_lost() const;

  /// Per agent, the DEADLINEs its state stream missed since the last call
  /// (wall clock: in lockstep the whole team pauses when one vehicle is slow).
  std::map<int, std::uint64_t> take_deadline_misses();

  /// Agents whose process died: its liveliness token has been lost for
  /// confirm_loss_s (three leases: the monitor does not know the mode, and a
  /// stall is not a death) while still matched (an orderly exit unmatches at
  /// once), or silent_while_team_goes_on (peer_health.hpp). Each id is
  /// returned once.
  std::vector<int> take_lost();

 private:
  using StateReader = continuum::dds::Reader<msg::AgentState, msg::AgentStatePubSubType>;
  using TruthReader = continuum::dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType>;
  using MissionReader = continuum::dds::Reader<msg::MissionCommand, msg::MissionCommandPubSubType>;

  // Everything a DDS callback touches is declared before the participant and
  // its readers, so that it outlives them: readers go first, the participant
  // next, and no callback outlives what it writes.
  std::mutex mutex_;
  std::condition_variable cv_;
  Inbox inbox_;
  HealthLimits limits_;
  std::map<std::size_t, TokenHealth> tokens_;  ///< tokens reported lost, by reader index
  std::vector<int> ids_;                       ///< agent of each state reader
  std::map<std::size_t, std::chrono::steady_clock::time_point> last_state_;  ///< under mutex_
  std::map<std::size_t, double> last_stamp_;  ///< newest state stamp per reader, under mutex_
  std::set<std::size_t> reported_;
  std::map<int, std::uint64_t> deadline_misses_;  ///< agent -> misses, under mutex_
  Recording* recording_ = nullptr;
  continuum::dds::Participant participant_;
  std::vector<std::unique_ptr<continuum::dds::AliveWatch>> alive_;  ///< per reader index
  std::vector<std::unique_ptr<StateReader>> states_;
  std::unique_ptr<TruthReader> truth_;
  std::unique_ptr<MissionReader> mission_;
  std::unique_ptr<StreamTaps> taps_;
};

}  // namespace continuum::monitor

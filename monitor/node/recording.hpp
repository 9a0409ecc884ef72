// continuum-monitor --record FILE and --foxglove PORT: the flight as one
// MCAP file and as a live Foxglove view (docs/foxglove.md), the same channels
// on both (a record::Tee of the McapWriter and the live server's
// record::WsProtocol; either may be absent). Every team topic as it travelled, one channel per DDS
// topic (the CDR bytes, schema: the project's IDL), and the monitor's view of the flight
// (monitor::TeamView: frames, scene, margins, events). Log time is the
// sample's simulated time: AgentState.stamp_s, GroundTruth.time_s,
// SensorFrame.time_s, VehicleFrame.time_s, SetpointCommand's setpoint time,
// MotorCommand's tick / control rate; a MissionCommand (no time of its own)
// gets the newest time recorded before it.
//
// DDS threads hand samples over with tap() (a copy of the bytes under a
// mutex); the monitor's thread writes them with drain(), so the writer never
// runs in a DDS thread and a slow disk never slows a reader.
// A write that fails (a full disk) ends the recording, said once on stderr
// and in the summary; the flight goes on being judged and served live.
//
// Topics (docs/topics.md): besides what MonitorNode reads (states, ground
// truth, mission), StreamTaps
//   reads continuum/sim/vehicle/<id>/sensors       kStream, per agent (vehicle.interface motors)
//         continuum/agent/<id>/motor_command       kStream, per agent (motors)
//         continuum/sim/vehicle/<id>/odometry      kStream, per agent (setpoint)
//         continuum/agent/<id>/setpoint            kStream, per agent (setpoint)
//   writes nothing
// kStream readers are BEST_EFFORT and VOLATILE with no deadline: they match
// any writer and can never make one wait.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "continuum.h"
#include "continuum/config.hpp"
#include "continuum/dds/cdr.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/monitor/evaluator.hpp"
#include "continuum/monitor/team_view.hpp"
#include "continuum/record/mcap_writer.hpp"
#include "continuum/record/tee.hpp"
#include "continuumPubSubTypes.h"

namespace continuum::monitor {

class Recording {
 public:
  /// Creates the file (`path` empty: none) and registers every channel on it
  /// and on `live` (nullptr: none; it must outlive the recording). Throws
  /// std::runtime_error.
  Recording(const std::string& path, record::Sink* live, const TeamConfig& cfg, const Evaluator& ev,
            record::McapOptions opt);
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  /// The channel of a DDS topic (registered at construction); 0: not recorded.
  std::uint16_t channel(const std::string& topic) const;
  /// Whether a sample of the channel goes anywhere now (always with a file;
  /// live only, while a client subscribes to it): a tap skips encoding it
  /// otherwise. Any thread.
  bool wanted(std::uint16_t channel) const { return tee_.wants(channel); }

  // DDS threads. Each topic's reader encodes with its own encoder.
  void tap(std::uint16_t channel, double time_s, std::span<const std::uint8_t> cdr);
  /// At the newest time tapped so far.
  void tap_untimed(std::uint16_t channel, std::span<const std::uint8_t> cdr);
  void tap(const msg::AgentState& m);
  void tap(const msg::GroundTruth& m);
  void tap(const msg::MissionCommand& m);

  // The monitor's thread.
  /// Writes what the DDS threads handed over.
  void drain();
  void on_sample(const Sample& s, const Evaluation& e);
  void on_event(double time_s, record::foxglove::LogLevel level, const std::string& message);
  /// drain(), then the summary and the footer.
  void close();

  /// Newest log time recorded so far (s): the time of an event that has none.
  double newest_s();
  /// The summary's "recording" section: the file, its messages, chunks and
  /// bytes, and the AgentState messages recorded per agent; no file: null.
  nlohmann::json summary();

  double control_rate_hz() const { return control_rate_hz_; }

 private:
  // Runs the file's close; a failure ends the recording (failed_), as the
  // tee does for a failed write.
  template <class F>
  void guarded(F&& write);
  std::string failed_;  ///< why the recording ended early; empty: it did not

  struct Item {
    std::uint16_t channel;
    std::uint64_t log_ns;
    std::vector<std::uint8_t> data;
  };
  std::string path_;
  double control_rate_hz_;
  std::optional<record::McapWriter> writer_;
  record::Tee tee_;  ///< the writer (first, if any) and the live view
  std::map<std::string, std::uint16_t> channels_;
  std::unique_ptr<monitor::TeamView> view_;

  std::mutex mutex_;  ///< guards the members below
  std::vector<Item> queue_;
  std::uint64_t newest_ns_ = 0;
  std::map<int, std::uint64_t> states_;  ///< AgentState messages tapped, per agent
  /// agent -> channel (read-only after construction)
  std::map<int, std::uint16_t> state_channel_;
  std::uint16_t truth_ = 0, mission_ = 0;
  dds::CdrEncoder<msg::AgentState, msg::AgentStatePubSubType> state_cdr_;
  dds::CdrEncoder<msg::GroundTruth, msg::GroundTruthPubSubType> truth_cdr_;
  dds::CdrEncoder<msg::MissionCommand, msg::MissionCommandPubSubType> mission_cdr_;
};

/// The 400 Hz (or setpoint) streams of every agent, read for the recording
/// only. Create it on the monitor's participant, after the Recording.
class StreamTaps {
 public:
  StreamTaps(dds::Participant& p, const TeamConfig& cfg, const std::vector<int>& ids,
             Recording& rec);
  /// One stream's reader (recording.cpp).
  struct Tap {
    virtual ~Tap() = default;
  };

 private:
  std::vector<std::shared_ptr<Tap>> taps_;
};

}  // namespace continuum::monitor

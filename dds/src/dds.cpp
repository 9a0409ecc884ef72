#include "continuum/dds/dds.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdio>

namespace continuum::dds {

Participant::Participant(int domain_id, const std::string& name) : domain_id_(domain_id) {
  if (domain_id < 0 || domain_id > 232)
    throw DdsError("DDS domain id " + std::to_string(domain_id) + " out of range 0..232");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Reads FASTRTPS_DEFAULT_PROFILES_FILE when set (the launcher sets a localhost profile).
  factory->load_profiles();
  fdds::DomainParticipantQos qos;
  factory->get_default_participant_qos(qos);
  qos.name(name);
  participant_ = factory->create_participant(domain_id, qos);
  if (!participant_)
    throw DdsError("cannot create DDS participant on domain " + std::to_string(domain_id));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber");
  }
}

Participant::~Participant() {
  // Writers and readers are owned (and deleted) by their RAII wrappers first.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

eprosima::fastrtps::Duration_t duration(double s) {
  const auto sec = static_cast<std::int32_t>(s);
  return eprosima::fastrtps::Duration_t(sec, static_cast<std::uint32_t>((s - sec) * 1e9));
}

namespace {

/// The parts of a preset that writers and readers share; `keep_all_samples`
/// is the history bound of kLossless (the reader holds more than the writer).
template <class EndpointQos>
void apply_preset(EndpointQos& q, Qos qos, int keep_all_samples) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // No data-sharing: with it, a peer killed (kill -9) while notifying this
  // process leaves a shared interprocess mutex locked, and Fast DDS 2.9.1
  // aborts the survivor ("Interprocess mutex timeout when locking. Possible
  // deadlock: owner died without unlocking?"), seen on the simulator when an
  // agent was killed mid-flight. The SHM transport still carries the data.
  q.data_sharing().off();
  switch (qos) {
    case Qos::kStream:
      // Best effort: the lockstep protocol repairs a lost frame or command
      // itself (the simulator re-sends the frame, the agent re-answers), and
      // reliability's heartbeats and acknacks were the largest per-tick cost:
      // dropping them took the five-vehicle lockstep flight from about 5x to
      // about 9x real time here with data-sharing (docs/topics.md).
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 8;
      break;
    case Qos::kLossless:
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      q.resource_limits().max_samples = keep_all_samples;
      q.resource_limits().max_instances = 1;
      q.resource_limits().max_samples_per_instance = keep_all_samples;
      break;
    case Qos::kLatched:
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      // (Also seen here: a late-joining reader never got the transient-local
      // sample over data-sharing.)
      break;
  }
}

template <class EndpointQos>
void apply_watch(EndpointQos& q, const Watch& w) {
  if (w.deadline_s > 0.0) q.deadline().period = duration(w.deadline_s);
}

}  // namespace

fdds::DataWriterQos writer_qos(const Participant& p, Qos qos, const Watch& watch) {
  fdds::DataWriterQos q;
  p.publisher()->get_default_datawriter_qos(q);
  apply_preset(q, qos, 512);
  if (qos == Qos::kLossless) {
    // KEEP_LAST on the writer side: a reliable KEEP_ALL writer blocks once a
    // reader has left 512 samples unacknowledged, and a reader in a killed
    // process stays matched until its participant's lease expires: every
    // teammate's state writer would then block the team. A
    // live reader 512 samples behind loses the oldest instead, and is told
    // (on_sample_lost, counted by Reader::samples_lost).
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 512;
  }
  apply_watch(q, watch);
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(1, 0);
  q.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // Fast heartbeats so a lost packet is repaired in about a tick, not in 3 s.
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 10'000'000);
  return q;
}

fdds::DataReaderQos reader_qos(const Participant& p, Qos qos, const Watch& watch) {
  fdds::DataReaderQos q;
  p.subscriber()->get_default_datareader_qos(q);
  apply_preset(q, qos, 4096);
  apply_watch(q, watch);
  return q;
}

void report_incompatible_qos(const std::string& topic, bool reader, std::uint32_t policy_id) {
  const char* name = "a";
  switch (policy_id) {
    case fdds::DEADLINE_QOS_POLICY_ID:
      name = "its DEADLINE";
      break;
    case fdds::LIVELINESS_QOS_POLICY_ID:
      name = "its LIVELINESS";
      break;
    case fdds::RELIABILITY_QOS_POLICY_ID:
      name = "its RELIABILITY";
      break;
    case fdds::DURABILITY_QOS_POLICY_ID:
      name = "its DURABILITY";
      break;
    default:
      break;
  }
  std::fprintf(
      stderr,
      "continuum: DDS %s on %s cannot match a %s: %s QoS policy (id %u) is incompatible; "
      "do both processes load the same faults section, and run --realtime both or neither?\n",
      reader ? "reader" : "writer", topic.c_str(), reader ? "writer" : "reader", name, policy_id);
}

}  // namespace continuum::dds

#include "continuum/dds/dds.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "continuum/dds/lease.hpp"
#include "continuum/dds/ports.hpp"
#include "continuum/dds/profile.hpp"
#include "continuum/dds/security.hpp"

namespace continuum::dds {

void add_security(fdds::DomainParticipantQos& qos, const IdentityFiles& f) {
  auto& props = qos.properties().properties();
  auto uri = [](const std::string& path) { return "file://" + path; };
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                     uri(f.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

namespace {

std::string& trace_name() {
  static std::string name;
  return name;
}

std::string prefix_of(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream os;
  os << guid.guidPrefix;
  return os.str();
}

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

/// Participant-level discovery and authentication events: traced on request,
/// and, secured, each peer's handshake recorded (Participant::stalled_handshakes).
class Participant::Listener : public fdds::DomainParticipantListener {
 public:
  explicit Listener(bool secured) : secured_(secured) {}

  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using I = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string guid = prefix_of(info.info.m_guid);
    const std::string name = info.info.m_participantName.to_string();
    if (secured_) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (info.status == I::DISCOVERED_PARTICIPANT)
        handshakes_.discovered(guid, name, steady_s());
      else if (info.status == I::REMOVED_PARTICIPANT || info.status == I::DROPPED_PARTICIPANT)
        handshakes_.removed(guid);
    }
    if (!trace_enabled()) return;
    const char* what = info.status == I::DISCOVERED_PARTICIPANT    ? "discovered"
                       : info.status == I::CHANGED_QOS_PARTICIPANT ? "changed"
                       : info.status == I::REMOVED_PARTICIPANT     ? "removed"
                                                                   : "dropped";
    trace(std::string(what) + " participant " + name + " " + guid);
  }
  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using I = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    const bool ok = info.status == I::AUTHORIZED_PARTICIPANT;
    const std::string guid = prefix_of(info.guid);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (ok)
        handshakes_.authorized(guid);
      else
        handshakes_.refused(guid);
    }
    if (trace_enabled())
      trace(std::string(ok ? "authorized" : "UNAUTHORIZED") + " participant " + guid);
  }

  std::vector<Handshakes::Stalled> stalled(double after_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    return handshakes_.stalled(steady_s(), after_s);
  }

 private:
  const bool secured_;
  std::mutex mutex_;
  Handshakes handshakes_;
};

bool trace_enabled() {
  static const bool on = std::getenv("CONTINUUM_DDS_TRACE") != nullptr;
  return on;
}

void trace(const std::string& what) {
  if (!trace_enabled()) return;
  const double t =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::fprintf(stderr, "continuum-dds %s %.3f s: %s\n", trace_name().c_str(), t, what.c_str());
}

Participant::Participant(int domain_id, const std::string& name, const std::string& security_dir)
    : domain_id_(domain_id), secured_(!security_dir.empty()) {
  log_to_stderr();
  if (domain_id < 0 || domain_id > 232)
    throw DdsError("DDS domain id " + std::to_string(domain_id) + " out of range 0..232");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Reads FASTRTPS_DEFAULT_PROFILES_FILE when set (the launcher sets a localhost profile).
  factory->load_profiles();
  fdds::DomainParticipantQos qos;
  factory->get_default_participant_qos(qos);
  qos.name(name);
  qos.wire_protocol().builtin.mutation_tries = kParticipantIdTries;
  if (!security_dir.empty()) {
    // Fast DDS says only "initialization error" about a bad file: say what it is.
    const IdentityFiles files = identity_files(security_dir);
    if (const std::string err = check_identity(files, domain_id, {}); !err.empty())
      throw DdsError("DDS Security: " + err);
    add_security(qos, files);
  }
  {
    // A participant with the default (SIMPLE) discovery becomes a client of
    // the servers ROS_DISCOVERY_SERVER lists; one whose profile says CLIENT is one.
    const auto& disc = qos.wire_protocol().builtin.discovery_config;
    const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
    const bool client =
        disc.discoveryProtocol == eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT ||
        (disc.discoveryProtocol == eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE &&
         servers != nullptr && *servers != '\0');
    auto& lease = qos.wire_protocol().builtin.discovery_config.leaseDuration;
    const double profile_s = static_cast<double>(lease.to_ns()) * 1e-9;
    if (const double s = participant_lease_s(profile_s, secured_, client); s > profile_s)
      lease = duration(s);
  }
  if (secured_ || trace_enabled()) listener_ = std::make_unique<Listener>(secured_);
  if (trace_enabled()) {
    trace_name() = name;
    // Fast DDS's warnings only on request: under security they come by the
    // thousand per second while keys are exchanged ("No key material yet").
    if (std::string(std::getenv("CONTINUUM_DDS_TRACE")) == "fastdds")
      eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Warning);
  }
  participant_ =
      factory->create_participant(domain_id, qos, listener_.get(), fdds::StatusMask::none());
  if (trace_enabled())
    trace("participant " +
          prefix_of(participant_ ? participant_->guid() : eprosima::fastrtps::rtps::GUID_t()));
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

std::vector<Handshakes::Stalled> Participant::stalled_handshakes(double after_s) const {
  if (!secured_ || !listener_) return {};
  return listener_->stalled(after_s);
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
  // No data-sharing: a peer killed (kill -9) while notifying this process
  // leaves a shared interprocess mutex locked, and Fast DDS 2.9.1 then aborts
  // the survivor ("owner died without unlocking"); a team must outlive any
  // one agent (docs/reliability.md).
  q.data_sharing().off();
  switch (qos) {
    case Qos::kStream:
      // Best effort: the lockstep protocol repairs a lost frame or command
      // itself (the simulator re-sends the frame, the agent re-answers), so
      // reliability's heartbeats and acknacks, the largest per-tick cost of
      // a reliable stream, buy nothing here (docs/topics.md).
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
      break;
    case Qos::kPx4Out:
    case Qos::kPx4In:
      // The writer of kPx4Out turns transient local in writer_qos.
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 8;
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
  if (qos == Qos::kPx4Out) q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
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
  // A lost packet is repaired within 100 ms (not Fast DDS's 3 s), inside the
  // 250 ms state deadline; faster periodic heartbeats cost every reader of
  // every state in CPU, which grows with the team (docs/architecture.md).
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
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

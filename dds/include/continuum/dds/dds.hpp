// Thin RAII layer over Fast DDS 2.9: one participant per process, typed
// writers and readers that own their entities, and the project's QoS presets.
// Topic names live in topics.hpp; docs/topics.md documents every topic.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "continuum/handshakes.hpp"

namespace continuum::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// QoS presets. Fast DDS 2.9 defaults (reader BEST_EFFORT/VOLATILE, KEEP_LAST 1,
/// 100 ms blocking writes) are wrong for lockstep, so every endpoint picks one.
enum class Qos {
  /// Lockstep exchange (sensors, motor commands): best effort, volatile, keep last 8;
  /// the lockstep protocol re-sends what is lost (docs/topics.md).
  kStream,
  /// Samples nobody may miss (ground truth and states for the monitor and logs):
  /// reliable; the reader keeps all (4096), the writer its last 512, so a dead
  /// reader cannot block it and a live one that far behind is told what it lost.
  kLossless,
  /// Commands for late joiners too (mission start): reliable, transient local, keep last 1.
  kLatched,
  /// PX4's fmu/out topics (docs/px4.md): PX4's uXRCE-DDS writers are best
  /// effort and transient local, its readers' peers best effort and volatile
  /// (a reliable reader never matches them); keep last 8.
  kPx4Out,
  /// PX4's fmu/in topics: PX4 reads them best effort and volatile; keep last 8.
  kPx4In,
};

/// CONTINUUM_DDS_TRACE set (to anything): every participant of this process
/// says on stderr, stamped with the wall clock, which participants it
/// discovers and authenticates and when each endpoint's match count changes;
/// set to `fastdds`, Fast DDS's own warnings go to stderr too. For diagnosing
/// discovery (docs/security.md).
bool trace_enabled();
/// One trace line (when tracing): "continuum-dds <process> <t> s: <what>".
void trace(const std::string& what);

/// The process's single DomainParticipant (the design's "one per process").
class Participant {
 public:
  /// `security_dir`: this process's identity directory (continuum-pki,
  /// security.hpp), checked first (DdsError with the file and the reason);
  /// empty: no DDS Security.
  Participant(int domain_id, const std::string& name, const std::string& security_dir = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  bool secured() const { return secured_; }

  /// Secured: the peers discovered more than `after_s` (s, wall) ago whose
  /// handshake neither succeeded nor was refused (handshakes.hpp); empty unsecured.
  std::vector<Handshakes::Stalled> stalled_handshakes(double after_s) const;

  /// The topic of that name, created on first use; the type is registered once.
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport type(new PubSubType());
    const std::string type_name = type.get_type_name();
    if (participant_->find_type(type_name).empty()) {
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        throw DdsError("cannot register type " + type_name);
    }
    fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw DdsError("cannot create topic " + name);
    topics_[name] = t;
    return t;
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  int domain_id_;
  bool secured_ = false;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  class Listener;
  std::unique_ptr<Listener> listener_;  ///< outlives participant_ (deleted in ~Participant)
};

/// A DEADLINE on a periodic stream (docs/reliability.md), wall clock. Writer
/// and reader of a topic must use the same deadline: a reader asking for a
/// shorter one than its writer offers never matches (Fast DDS then calls the
/// incompatible-QoS listeners below, which say so on stderr). Liveliness is
/// not here: every process has one token for it (alive.hpp).
struct Watch {
  double deadline_s = 0.0;  ///< 0: none (Fast DDS's infinite default)
  /// Reader side, in Fast DDS's event thread, once per deadline period that
  /// passes without a sample (so repeatedly while the writer is silent).
  std::function<void()> on_deadline_missed;
};

struct IdentityFiles;
/// The DDS Security plugins and this identity's files (security.hpp) as Fast
/// DDS reads them, every value a file:/// URI of an absolute path. Participant
/// does this; for a participant built by hand (tests).
void add_security(fdds::DomainParticipantQos& qos, const IdentityFiles& files);

/// Seconds as a Fast DDS duration.
eprosima::fastrtps::Duration_t duration(double s);

fdds::DataWriterQos writer_qos(const Participant&, Qos, const Watch& = {});
fdds::DataReaderQos reader_qos(const Participant&, Qos, const Watch& = {});

/// One stderr line for an endpoint that cannot match a peer (a QoS policy they
/// disagree on, e.g. two processes loaded different faults sections).
void report_incompatible_qos(const std::string& topic, bool reader, std::uint32_t policy_id);

/// Counts matched readers and missed offered deadlines. Fast DDS 2.9.1 crashes
/// when a writer with a deadline has no listener of its own: every Writer gets
/// one of these.
class MatchCounter : public fdds::DataWriterListener {
 public:
  explicit MatchCounter(std::string topic = {}) : topic_(std::move(topic)) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (trace_enabled())
      trace("writer " + topic_ + " matched " + std::to_string(s.current_count) + " reader(s)");
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus&) override {
    deadlines_missed_.fetch_add(1);
  }
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& s) override {
    if (!incompatible_reported_.exchange(true))
      report_incompatible_qos(topic_, false, s.last_policy_id);
  }
  int matched() const { return matched_.load(); }
  std::uint64_t deadlines_missed() const { return deadlines_missed_.load(); }

 private:
  std::string topic_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadlines_missed_{0};
  std::atomic<bool> incompatible_reported_{false};
};

/// Typed writer owning its DataWriter.
template <class T, class PubSubType>
class Writer {
 public:
  Writer(Participant& p, const std::string& topic_name, Qos qos, const Watch& watch = {})
      : p_(p), listener_(topic_name) {
    fdds::Topic* t = p.topic<PubSubType>(topic_name);
    writer_ = p.publisher()->create_datawriter(t, writer_qos(p, qos, watch), &listener_);
    if (!writer_) throw DdsError("cannot create writer on " + topic_name);
  }
  ~Writer() {
    writer_->set_listener(nullptr);
    p_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// False when Fast DDS refused the sample (history full past max_blocking_time).
  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  int matched() const { return listener_.matched(); }
  std::uint64_t deadlines_missed() const { return listener_.deadlines_missed(); }
  fdds::DataWriter* get() const { return writer_; }

 private:
  Participant& p_;
  MatchCounter listener_;
  fdds::DataWriter* writer_ = nullptr;
};

/// Typed reader owning its DataReader; `on_sample` runs in Fast DDS's
/// receive thread for every valid sample, in order.
template <class T, class PubSubType>
class Reader : private fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&)>;

  Reader(Participant& p, const std::string& topic_name, Qos qos, Callback on_sample,
         Watch watch = {})
      : p_(p), topic_(topic_name), on_sample_(std::move(on_sample)), watch_(std::move(watch)) {
    fdds::Topic* t = p.topic<PubSubType>(topic_name);
    reader_ = p.subscriber()->create_datareader(t, reader_qos(p, qos, watch_), this);
    if (!reader_) throw DdsError("cannot create reader on " + topic_name);
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    p_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const { return matched_.load(); }
  std::uint64_t deadlines_missed() const { return deadlines_missed_.load(); }
  /// Samples a reliable writer dropped before this reader had them (it was
  /// more than the writer's history behind).
  std::uint64_t samples_lost() const { return samples_lost_.load(); }
  fdds::DataReader* get() const { return reader_; }

 private:
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override {
    deadlines_missed_.fetch_add(1);
    if (watch_.on_deadline_missed) watch_.on_deadline_missed();
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    if (!incompatible_reported_.exchange(true))
      report_incompatible_qos(topic_, true, s.last_policy_id);
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    samples_lost_.store(static_cast<std::uint64_t>(s.total_count));
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample_);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (trace_enabled())
      trace("reader " + topic_ + " matched " + std::to_string(s.current_count) + " writer(s)");
  }

  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  Participant& p_;
  std::string topic_;
  Callback on_sample_;
  Watch watch_;
  T sample_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadlines_missed_{0};
  std::atomic<bool> incompatible_reported_{false};
  std::atomic<std::uint64_t> samples_lost_{0};
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace continuum::dds

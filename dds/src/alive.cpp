#include "continuum/dds/alive.hpp"

#include <chrono>

namespace continuum::dds {

namespace {

template <class EndpointQos>
void alive_qos(EndpointQos& q, double lease_s) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.data_sharing().off();  // as every preset: no shared mutex a kill -9 can leave locked
  q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = duration(lease_s);
}

}  // namespace

AliveToken::AliveToken(Participant& p, const std::string& topic, double lease_s)
    : p_(p), listener_(topic) {
  fdds::DataWriterQos q;
  p.publisher()->get_default_datawriter_qos(q);
  alive_qos(q, lease_s);
  writer_ = p.publisher()->create_datawriter(p.topic<msg::AlivePubSubType>(topic), q, &listener_);
  if (!writer_) throw DdsError("cannot create writer on " + topic);
  const auto period = std::chrono::duration<double>(lease_s / 3.0);
  pump_ = std::jthread([this, period](std::stop_token stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop.stop_requested()) {
      writer_->assert_liveliness();
      cv_.wait_for(lock, stop, period, [] { return false; });
    }
  });
}

AliveToken::~AliveToken() {
  pump_.request_stop();
  if (pump_.joinable()) pump_.join();
  writer_->set_listener(nullptr);
  p_.publisher()->delete_datawriter(writer_);
}

AliveWatch::AliveWatch(Participant& p, const std::string& topic, double lease_s,
                       std::function<void(bool)> on_change)
    : p_(p), topic_(topic), on_change_(std::move(on_change)) {
  fdds::DataReaderQos q;
  p.subscriber()->get_default_datareader_qos(q);
  alive_qos(q, lease_s);
  reader_ = p.subscriber()->create_datareader(p.topic<msg::AlivePubSubType>(topic), q, this);
  if (!reader_) throw DdsError("cannot create reader on " + topic);
}

AliveWatch::~AliveWatch() {
  reader_->set_listener(nullptr);
  p_.subscriber()->delete_datareader(reader_);
}

void AliveWatch::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) {
  if (trace_enabled())
    trace("token " + topic_ + " alive " + std::to_string(s.alive_count) + ", not alive " +
          std::to_string(s.not_alive_count));
  // One token per topic, so alive_count is 0 or 1; an orderly exit unmatches
  // (alive_count_change -1 with not_alive unchanged), which is not a loss.
  if (s.not_alive_count_change > 0 && s.alive_count == 0) {
    alive_.store(false);
    if (on_change_) on_change_(false);
  } else if (s.alive_count_change > 0) {
    alive_.store(true);
    if (on_change_) on_change_(true);
  } else if (s.alive_count == 0) {
    alive_.store(false);
  }
}

void AliveWatch::on_requested_incompatible_qos(fdds::DataReader*,
                                               const fdds::RequestedIncompatibleQosStatus& s) {
  if (!incompatible_reported_.exchange(true))
    report_incompatible_qos(topic_, true, s.last_policy_id);
}

}  // namespace continuum::dds

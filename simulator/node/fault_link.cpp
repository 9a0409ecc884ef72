#include "fault_link.hpp"

#include "continuum/dds/topics.hpp"

namespace continuum::sim {

FaultLink::FaultLink(dds::Participant& p, std::vector<Fault> faults, TimeMode mode,
                     double ack_timeout_s, std::function<void(int)> on_gone,
                     std::function<void()> on_word)
    : hold_(std::move(faults), mode, ack_timeout_s),
      on_gone_(std::move(on_gone)),
      on_word_(std::move(on_word)) {
  notice_writer_ = std::make_unique<dds::Writer<msg::FaultNotice, msg::FaultNoticePubSubType>>(
      p, dds::topics::fault_notice(), dds::Qos::kLatched);
  evidence_ = std::make_unique<dds::Reader<msg::LaunchEvidence, msg::LaunchEvidencePubSubType>>(
      p, dds::topics::launch_evidence(), dds::Qos::kLatched,
      [this](const msg::LaunchEvidence& e) { on_evidence(e); });
}

FaultLink::~FaultLink() { evidence_.reset(); }

std::vector<FaultHold::Due> FaultLink::due(std::uint64_t tick, double t_s, double now_s) {
  std::vector<FaultHold::Due> due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    due = hold_.due(t_s, now_s);
  }
  if (due.empty()) return due;
  for (const FaultHold::Due& d : due) {
    msg::FaultDue m;
    m.seq(d.seq);
    m.kind(static_cast<std::uint8_t>(d.fault.kind));
    m.agent(d.fault.agent);
    m.tick(tick);
    m.time_s(t_s);
    notice_.due().push_back(m);
  }
  notice_writer_->write(notice_);
  return due;
}

FaultHold::State FaultLink::state(double now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hold_.state(now_s);
}

double FaultLink::hold_until_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hold_.hold_until_s();
}

void FaultLink::on_evidence(const msg::LaunchEvidence& e) {
  std::vector<int> news;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto* ids : {&e.exited(), &e.stopped()})
      for (int id : *ids)
        if (gone_.insert(id).second) news.push_back(id);
  }
  // The agents first: a kill's word and its agent's end come in one sample,
  // and the vehicle must be lost before the hold ends.
  for (int id : news) on_gone_(id);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::uint32_t seq : e.acted()) hold_.acked(seq);
  }
  on_word_();
}

}  // namespace continuum::sim

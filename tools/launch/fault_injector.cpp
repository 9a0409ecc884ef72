#include "fault_injector.hpp"

#include <algorithm>

#include "continuum/dds/topics.hpp"

namespace continuum::launch {

FaultInjector::FaultInjector(dds::Participant& p) {
  writer_ = std::make_unique<dds::Writer<msg::LaunchEvidence, msg::LaunchEvidencePubSubType>>(
      p, dds::topics::launch_evidence(), dds::Qos::kLatched);
  notices_ = std::make_unique<dds::Reader<msg::FaultNotice, msg::FaultNoticePubSubType>>(
      p, dds::topics::fault_notice(), dds::Qos::kLatched,
      [this](const msg::FaultNotice& n) { on_notice(n); });
}

FaultInjector::~FaultInjector() { notices_.reset(); }

void FaultInjector::on_notice(const msg::FaultNotice& n) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const msg::FaultDue& d : n.due()) {
    if (!seen_.insert(d.seq()).second) continue;
    Fault f;
    f.kind = static_cast<FaultKind>(d.kind());
    f.agent = d.agent();
    f.at_s = d.time_s();
    due_.push_back({d.seq(), f, d.tick(), d.time_s()});
  }
}

std::vector<FaultInjector::Due> FaultInjector::take_due() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Due> out;
  out.swap(due_);
  return out;
}

void FaultInjector::acted(std::uint32_t seq) {
  std::lock_guard<std::mutex> lock(mutex_);
  evidence_.acted().push_back(seq);
  publish();
}

void FaultInjector::exited(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& v = evidence_.exited();
  if (std::find(v.begin(), v.end(), id) != v.end()) return;
  v.push_back(id);
  publish();
}

void FaultInjector::stopped(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  evidence_.stopped().push_back(id);
  publish();
}

void FaultInjector::publish() {
  evidence_.revision(evidence_.revision() + 1);
  writer_->write(evidence_);
}

}  // namespace continuum::launch

#include "continuum/monitor/assembler.hpp"

#include <utility>

namespace continuum::monitor {

const char* to_string(PositionSource s) {
  switch (s) {
    case PositionSource::kAuto:
      return "auto";
    case PositionSource::kTruth:
      return "ground_truth";
    case PositionSource::kEstimate:
      return "estimate";
  }
  return "?";
}

SampleAssembler::SampleAssembler(std::vector<int> ids, PositionSource source, double truth_wait_s)
    : ids_(std::move(ids)),
      idset_(ids_.begin(), ids_.end()),
      source_(source),
      truth_wait_s_(truth_wait_s) {}

bool SampleAssembler::complete(const Pending& p) const {
  for (int id : ids_)
    if (!p.states.count(id) && !(lost_.count(id) && last_state_.count(id))) return false;
  if (source_ == PositionSource::kEstimate) return true;
  if (!p.truth) return false;
  for (int id : ids_)
    if (!p.truth->positions_m.count(id)) return false;
  return true;
}

void SampleAssembler::emit(std::map<std::uint64_t, Pending>::iterator it) {
  // Every source has delivered this tick, so none will deliver an earlier one.
  dropped_ += static_cast<std::size_t>(std::distance(pending_.begin(), it));
  const Pending& p = it->second;
  Sample s;
  s.tick = it->first;
  s.time_s = p.truth ? p.truth->time_s : p.states.begin()->second.stamp_s;
  for (int id : ids_) {
    const auto st = p.states.find(id);
    const StateFrame& f = st != p.states.end() ? st->second : last_state_.at(id);
    AgentInput a;
    a.mode = f.mode;
    a.estimate_m = f.position_m;
    if (p.truth) {
      a.truth_m = p.truth->positions_m.at(id);
      if (const auto q = p.truth->attitudes.find(id); q != p.truth->attitudes.end())
        a.attitude = q->second;
    }
    a.position_m = source_ == PositionSource::kEstimate ? f.position_m : *a.truth_m;
    a.local_desired_m = f.desired_position_m;
    a.reported_global_m = f.global_desired_m;
    a.mission_complete = f.mission_complete;
    s.agents[id] = a;
  }
  ready_.push_back(std::move(s));
  last_emitted_ = it->first;
  pending_.erase(pending_.begin(), std::next(it));
}

void SampleAssembler::settle(std::optional<std::uint64_t> tick) {
  if (tick) {
    // Only the tick that just gained a frame can have become complete.
    const auto it = pending_.find(*tick);
    if (it != pending_.end() && complete(it->second)) emit(it);
  } else {
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (complete(it->second)) {
        emit(it);
        it = pending_.begin();
      } else {
        ++it;
      }
    }
  }
  while (pending_.size() > kMaxPending) {
    pending_.erase(pending_.begin());
    ++dropped_;
  }
}

void SampleAssembler::add_truth(const TruthFrame& f) {
  if (source_ == PositionSource::kEstimate) return;
  truth_seen_ = true;
  if (source_ == PositionSource::kAuto) source_ = PositionSource::kTruth;
  latest_truth_ = f;
  if (last_emitted_ && f.tick <= *last_emitted_) return;  // its tick was judged already
  pending_[f.tick].truth = f;
  settle(f.tick);
}

void SampleAssembler::add_state(const StateFrame& f) {
  if (!idset_.count(f.id)) return;
  if (!first_stamp_) first_stamp_ = f.stamp_s;
  last_state_[f.id] = f;
  if (!last_emitted_ || f.tick > *last_emitted_) pending_[f.tick].states[f.id] = f;
  if (source_ == PositionSource::kAuto && !truth_seen_ &&
      f.stamp_s - *first_stamp_ >= truth_wait_s_) {
    source_ = PositionSource::kEstimate;
    settle(std::nullopt);  // every buffered tick may be complete now
  } else {
    settle(f.tick);
  }
}

void SampleAssembler::mark_lost(int id) {
  if (!idset_.count(id) || !lost_.insert(id).second) return;
  settle(std::nullopt);  // ticks waiting only for it are complete now
}

std::vector<Sample> SampleAssembler::take_ready() {
  std::vector<Sample> out;
  out.swap(ready_);
  return out;
}

}  // namespace continuum::monitor

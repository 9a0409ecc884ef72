#include "continuum/record/tee.hpp"

#include <stdexcept>

namespace continuum::record {

Tee::Tee(std::function<void(const std::string&, const std::string&)> on_failure)
    : on_failure_(std::move(on_failure)) {}

std::size_t Tee::add(Sink& s, std::string name) {
  if (channels_ > 0) throw std::logic_error("Tee: a sink is added after the channels");
  targets_.push_back({&s, std::move(name), {}, {}});
  return targets_.size() - 1;
}

template <class F>
void Tee::guarded(Target& t, F&& f) {
  if (!t.error.empty()) return;
  try {
    f();
  } catch (const std::exception& e) {
    t.error = e.what();
    if (t.error.empty()) t.error = "failed";
    if (on_failure_) on_failure_(t.name, t.error);
  }
}

std::uint16_t Tee::add_channel(const Channel& c) {
  if (channels_ == 0xffff) throw std::length_error("Tee: more than 65535 channels");
  for (Target& t : targets_) {
    t.ids.push_back(0);
    guarded(t, [&] { t.ids.back() = t.sink->add_channel(c); });
  }
  return ++channels_;
}

void Tee::write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                std::span<const std::uint8_t> data) {
  if (channel == 0 || channel > channels_) return;
  for (Target& t : targets_)
    guarded(t, [&] { t.sink->write(t.ids[channel - 1], log_time_ns, publish_time_ns, data); });
}

bool Tee::wants(std::uint16_t channel) const {
  if (channel == 0 || channel > channels_) return false;
  for (const Target& t : targets_)
    if (t.sink->wants(t.ids[channel - 1])) return true;
  return false;
}

}  // namespace continuum::record

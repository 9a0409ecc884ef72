// Several sinks as one (an MCAP recording and a live view of one flight): a
// channel is registered on every sink and a message written to each. A sink
// whose add_channel or write throws (a full disk) is left out from then on,
// its error kept and reported once, so the others go on. DDS-free; not
// thread-safe (one thread writes).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "continuum/record/channel.hpp"

namespace continuum::record {

class Tee final : public Sink {
 public:
  /// on_failure(name, what): once per sink, when it is left out.
  explicit Tee(std::function<void(const std::string&, const std::string&)> on_failure = {});
  /// Adds a sink before any channel is registered; `s` must outlive the tee.
  /// Returns its index.
  std::size_t add(Sink& s, std::string name);

  std::uint16_t add_channel(const Channel& c) override;
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data) override;

  /// Whether any sink wants the channel (a sink left out still counts).
  /// Callable from any thread once the channels are registered: it reads
  /// only the id tables and asks each sink.
  bool wants(std::uint16_t channel) const override;

  /// Why sink `i` was left out; empty: it was not.
  const std::string& error(std::size_t i) const { return targets_.at(i).error; }

 private:
  struct Target {
    Sink* sink;
    std::string name, error;
    std::vector<std::uint16_t> ids;  ///< the sink's id of tee channel k + 1
  };
  template <class F>
  void guarded(Target& t, F&& f);

  std::function<void(const std::string&, const std::string&)> on_failure_;
  std::vector<Target> targets_;
  std::uint16_t channels_ = 0;
};

}  // namespace continuum::record

// What a recording or a live view carries: channels (a topic, its message
// encoding and schema) and timestamped messages on them. The MCAP writer and
// the Foxglove WebSocket server are both Sinks.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace continuum::record {

struct Schema {
  std::string name;      ///< e.g. "continuum::msg::AgentState", "foxglove.SceneUpdate"
  std::string encoding;  ///< "omgidl", "jsonschema"
  std::string data;      ///< the schema text
};

struct Channel {
  std::string topic;             ///< e.g. "continuum/agent/4/state", "/scene"
  std::string message_encoding;  ///< "cdr", "json"
  Schema schema;
};

class Sink {
 public:
  virtual ~Sink() = default;
  /// Registers a channel; returns its id (unique within this sink).
  virtual std::uint16_t add_channel(const Channel& c) = 0;
  /// One message: log_time_ns is the sample's simulated time in ns.
  virtual void write(std::uint16_t channel, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) = 0;
  /// Whether a message on the channel would go anywhere now (a live view:
  /// whether a client subscribed to it), so that a writer may skip building
  /// it. Callable from any thread once the channels are registered.
  virtual bool wants(std::uint16_t /*channel*/) const { return true; }
};

}  // namespace continuum::record

#include "recording.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "continuum/dds/topics.hpp"
#include "continuum/record/idl.hpp"

namespace continuum::monitor {

namespace topics = continuum::dds::topics;

namespace {

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

Recording::Recording(const std::string& path, record::Sink* live, const TeamConfig& cfg,
                     const Evaluator& ev, record::McapOptions opt)
    : path_(path),
      control_rate_hz_(cfg.sim.control_rate_hz),
      tee_([this](const std::string&, const std::string& what) {
        failed_ = what;
        std::fprintf(stderr, "continuum-monitor: recording %s ends here: %s\n", path_.c_str(),
                     what.c_str());
      }) {
  if (!path.empty()) {
    writer_.emplace(path, std::move(opt));
    tee_.add(*writer_, "recording");
  }
  if (live) tee_.add(*live, "live");
  if (writer_)
    writer_->add_metadata(
        "continuum",
        {{"log_time",
          "simulated time of each sample (ns since the simulator's start); publish_time "
          "is the same"},
         {"wall_clock_start", utc_now()},
         {"config", cfg.file},
         {"config_fingerprint", std::to_string(cfg.fingerprint)},
         {"agents", std::to_string(cfg.agents.size())},
         {"dimension", std::to_string(cfg.team.dimension)},
         {"vehicle_interface", to_string(cfg.vehicle.interface)}});
  const bool setpoint = cfg.vehicle.interface == VehicleInterface::kSetpoint;
  auto add = [&](const std::string& topic, const std::string& type) {
    channels_[topic] = tee_.add_channel(record::cdr_channel(topic, type));
    return channels_[topic];
  };
  for (const int id : ev.ids()) {
    state_channel_[id] = add(topics::state(id), "AgentState");
    if (setpoint) {
      add(topics::odometry(id), "VehicleFrame");
      add(topics::setpoint(id), "SetpointCommand");
    } else {
      add(topics::sensors(id), "SensorFrame");
      add(topics::command(id), "MotorCommand");
    }
  }
  truth_ = add(topics::ground_truth(), "GroundTruth");
  mission_ = add(topics::mission(), "MissionCommand");
  view_ = std::make_unique<monitor::TeamView>(tee_, ev);
}

std::uint16_t Recording::channel(const std::string& topic) const {
  const auto it = channels_.find(topic);
  return it == channels_.end() ? 0 : it->second;
}

void Recording::tap(std::uint16_t channel, double time_s, std::span<const std::uint8_t> cdr) {
  const std::uint64_t t = to_ns(time_s);
  std::lock_guard<std::mutex> lock(mutex_);
  newest_ns_ = std::max(newest_ns_, t);
  if (wanted(channel)) queue_.push_back({channel, t, {cdr.begin(), cdr.end()}});
}

void Recording::tap_untimed(std::uint16_t channel, std::span<const std::uint8_t> cdr) {
  std::lock_guard<std::mutex> lock(mutex_);
  queue_.push_back({channel, newest_ns_, {cdr.begin(), cdr.end()}});
}

void Recording::tap(const msg::AgentState& m) {
  const auto ch = state_channel_.find(m.id());
  if (ch == state_channel_.end()) return;  // not of this team: the session says so
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t t = to_ns(m.stamp_s());
  newest_ns_ = std::max(newest_ns_, t);
  ++states_[m.id()];
  if (!wanted(ch->second)) return;
  const auto cdr = state_cdr_.encode(m);
  queue_.push_back({ch->second, t, {cdr.begin(), cdr.end()}});
}

void Recording::tap(const msg::GroundTruth& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t t = to_ns(m.time_s());
  newest_ns_ = std::max(newest_ns_, t);
  if (!wanted(truth_)) return;
  const auto cdr = truth_cdr_.encode(m);
  queue_.push_back({truth_, t, {cdr.begin(), cdr.end()}});
}

void Recording::tap(const msg::MissionCommand& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto cdr = mission_cdr_.encode(m);
  queue_.push_back({mission_, newest_ns_, {cdr.begin(), cdr.end()}});
}

template <class F>
void Recording::guarded(F&& write) {
  if (!failed_.empty()) return;
  try {
    write();
  } catch (const std::exception& e) {
    failed_ = e.what();
    std::fprintf(stderr, "continuum-monitor: recording %s ends here: %s\n", path_.c_str(),
                 failed_.c_str());
  }
}

void Recording::drain() {
  std::vector<Item> items;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(items, queue_);
  }
  for (const Item& i : items) tee_.write(i.channel, i.log_ns, i.log_ns, i.data);
}

void Recording::on_sample(const Sample& s, const Evaluation& e) { view_->on_sample(s, e); }

void Recording::on_event(double time_s, record::foxglove::LogLevel level,
                         const std::string& message) {
  view_->on_event(time_s, level, message);
}

double Recording::newest_s() {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<double>(newest_ns_) * 1e-9;
}

nlohmann::json Recording::summary() {
  if (!writer_) return nullptr;
  nlohmann::json states = nlohmann::json::object();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, _] : state_channel_) states[std::to_string(id)] = states_[id];
  }
  nlohmann::json j = {{"file", path_},
                      {"messages", writer_->message_count()},
                      {"chunks", writer_->chunk_count()},
                      {"bytes", writer_->bytes_written()},
                      {"agent_states", states}};
  if (!failed_.empty()) j["error"] = failed_;
  return j;
}

void Recording::close() {
  drain();
  guarded([&] {
    if (writer_ && !writer_->closed()) writer_->close();
  });
}

namespace {

// One stream's reader and its encoder; the reader goes first.
template <class T, class P>
struct TypedTap final : StreamTaps::Tap {
  dds::CdrEncoder<T, P> cdr;
  std::unique_ptr<dds::Reader<T, P>> reader;
};

template <class T, class P, class TimeOf>
std::shared_ptr<StreamTaps::Tap> tap_stream(dds::Participant& p, Recording& rec,
                                            const std::string& topic, TimeOf time_of) {
  auto t = std::make_shared<TypedTap<T, P>>();
  const std::uint16_t channel = rec.channel(topic);
  auto* raw = t.get();
  t->reader = std::make_unique<dds::Reader<T, P>>(
      p, topic, dds::Qos::kStream, [raw, &rec, channel, time_of](const T& m) {
        if (rec.wanted(channel)) rec.tap(channel, time_of(m), raw->cdr.encode(m));
      });
  return t;
}

}  // namespace

StreamTaps::StreamTaps(dds::Participant& p, const TeamConfig& cfg, const std::vector<int>& ids,
                       Recording& rec) {
  const double rate = rec.control_rate_hz();
  // PX4's topics are not recorded (docs/px4.md): no taps for them.
  if (cfg.vehicle.interface == VehicleInterface::kPx4) return;
  for (const int id : ids) {
    if (cfg.vehicle.interface == VehicleInterface::kSetpoint) {
      taps_.push_back(tap_stream<msg::VehicleFrame, msg::VehicleFramePubSubType>(
          p, rec, topics::odometry(id), [](const msg::VehicleFrame& m) { return m.time_s(); }));
      taps_.push_back(tap_stream<msg::SetpointCommand, msg::SetpointCommandPubSubType>(
          p, rec, topics::setpoint(id),
          [](const msg::SetpointCommand& m) { return m.setpoint().timestamp() * 1e-6; }));
    } else {
      taps_.push_back(tap_stream<msg::SensorFrame, msg::SensorFramePubSubType>(
          p, rec, topics::sensors(id), [](const msg::SensorFrame& m) { return m.time_s(); }));
      taps_.push_back(tap_stream<msg::MotorCommand, msg::MotorCommandPubSubType>(
          p, rec, topics::command(id),
          [rate](const msg::MotorCommand& m) { return static_cast<double>(m.tick()) / rate; }));
    }
  }
}

}  // namespace continuum::monitor

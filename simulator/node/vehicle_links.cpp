// SimNode's vehicle links, one class per vehicle interface (sim_node.hpp).
#include <algorithm>
#include <cstdio>

#include "continuum/dds/topics.hpp"
#include "continuum/node/convert_roles.hpp"
#include "continuum/sample_check.hpp"
#include "continuum/schedule.hpp"
#include "continuum/sim/autopilots.hpp"
#include "continuum/sim/esc_watchdog.hpp"
#include "sim_node.hpp"

namespace continuum::sim {

// An exchange every tick: each vehicle's ESCs drive its motors on its agent's
// latest MotorCommand (EscWatchdog).
class SimNode::MotorLinks final : public SimNode::Links {
 public:
  MotorLinks(SimNode& n, double deadline_s) : n_(n) {
    for (const Vehicle& v : n.vehicles_) {
      esc_.emplace_back(n.cfg_.vehicle.command_timeout_s);
      sensors_.push_back(
          std::make_unique<dds::Writer<msg::SensorFrame, msg::SensorFramePubSubType>>(
              n.participant_, dds::topics::sensors(v.id), dds::Qos::kStream,
              dds::Watch{deadline_s, {}}));
    }
    cut_.assign(n.vehicles_.size(), false);
    // Readers last: their callbacks index the vectors above, which must not move any more.
    for (std::size_t i = 0; i < n.vehicles_.size(); ++i)
      commands_.push_back(
          std::make_unique<dds::Reader<msg::MotorCommand, msg::MotorCommandPubSubType>>(
              n.participant_, dds::topics::command(n.vehicles_[i].id), dds::Qos::kStream,
              [this, i](const msg::MotorCommand& c) { on_command(i, c); },
              dds::Watch{deadline_s, [this, i] { n_.on_command_deadline(i); }}));
  }

  bool exchange(std::uint64_t) const override { return true; }
  std::size_t matched(std::size_t i) const override {
    return static_cast<std::size_t>(std::min(sensors_[i]->matched(), commands_[i]->matched()));
  }
  std::uint64_t deadlines_missed() const override {
    std::uint64_t n = 0;
    for (const auto& w : sensors_) n += w->deadlines_missed();
    return n;
  }
  void publish(std::size_t i) override {
    dds::to_msg(n_.world_.sensors(n_.vehicles_[i].id), frame_);
    sensors_[i]->write(frame_);
  }
  // The world's command of vehicle i this tick, from its ESCs, saying when
  // they stop and start driving its motors. A lost vehicle is down at once:
  // its motors are stopped the tick it is lost.
  bool fly(std::size_t i) override {
    const int id = n_.vehicles_[i].id;
    const double t = n_.world_.time_s();
    n_.world_.set_command(id, esc_[i].output(t));
    const bool cut = esc_[i].signal_lost(t);
    if (cut == cut_[i]) return true;
    cut_[i] = cut;
    // A lost vehicle's motors are stopped anyway; a done one is on the ground.
    if (n_.round_.lost(i) || n_.round_.done(i)) return true;
    if (cut) {
      ++n_.stats_.command_timeouts[id];
      std::fprintf(stderr,
                   "continuum-sim: agent %d: no motor command for %.3f s at t = %.3f s: its ESCs "
                   "stop driving the motors (vehicle.command_timeout)\n",
                   id, esc_[i].silence_s(t), t);
    } else {
      std::fprintf(stderr,
                   "continuum-sim: agent %d: motor commands back at t = %.3f s: its ESCs drive the "
                   "motors again\n",
                   id, t);
    }
    return true;
  }

 private:
  void on_command(std::size_t i, const msg::MotorCommand& c) {
    if (auto lock = n_.take_answer(i, c.tick(), c.flight_done()); lock.owns_lock())
      esc_[i].receive(dds::from_msg(c),
                      static_cast<double>(c.tick()) / n_.cfg_.sim.control_rate_hz);
  }

  SimNode& n_;
  std::vector<EscWatchdog> esc_;  ///< under mutex_
  std::vector<bool> cut_;         ///< the ESCs stopped driving the motors (said once)
  std::vector<std::unique_ptr<dds::Writer<msg::SensorFrame, msg::SensorFramePubSubType>>> sensors_;
  msg::SensorFrame frame_;  // reused: a SensorFrame is large-ish
  std::vector<std::unique_ptr<dds::Reader<msg::MotorCommand, msg::MotorCommandPubSubType>>>
      commands_;  ///< last: deleted first, as they call into the members above
};

// One exchange per state period: the autopilots fly every tick, those between
// on the setpoints of the last exchange.
class SimNode::SetpointLinks final : public SimNode::Links {
 public:
  SetpointLinks(SimNode& n, double deadline_s)
      : n_(n), autopilots_(n.cfg_), last_(n.vehicles_.size()), fresh_(n.vehicles_.size(), false) {
    for (const Vehicle& v : n.vehicles_)
      odometry_.push_back(
          std::make_unique<dds::Writer<msg::VehicleFrame, msg::VehicleFramePubSubType>>(
              n.participant_, dds::topics::odometry(v.id), dds::Qos::kStream,
              dds::Watch{deadline_s, {}}));
    for (std::size_t i = 0; i < n.vehicles_.size(); ++i)
      setpoints_.push_back(
          std::make_unique<dds::Reader<msg::SetpointCommand, msg::SetpointCommandPubSubType>>(
              n.participant_, dds::topics::setpoint(n.vehicles_[i].id), dds::Qos::kStream,
              [this, i](const msg::SetpointCommand& c) { on_setpoint(i, c); },
              dds::Watch{deadline_s, [this, i] { n_.on_command_deadline(i); }}));
  }

  bool exchange(std::uint64_t k) const override {
    return is_state_tick(k, n_.cfg_.sim.control_rate_hz, n_.cfg_.sim.mocap.rate_hz);
  }
  std::size_t matched(std::size_t i) const override {
    return static_cast<std::size_t>(std::min(odometry_[i]->matched(), setpoints_[i]->matched()));
  }
  std::uint64_t deadlines_missed() const override {
    std::uint64_t n = 0;
    for (const auto& w : odometry_) n += w->deadlines_missed();
    return n;
  }
  void sense() override { autopilots_.sense(n_.world_); }
  void publish(std::size_t i) override {
    const World& w = n_.world_;
    const int id = n_.vehicles_[i].id;
    dds::to_msg(w.tick(), w.time_s(), autopilots_.odometry(id), w.sensors(id).mocap_lost_total,
                frame_);
    odometry_[i]->write(frame_);
  }
  bool fly(std::size_t i) override {
    const int id = n_.vehicles_[i].id;
    if (fresh_[i]) autopilots_.set_setpoint(id, last_[i], n_.world_.time_s());
    fresh_[i] = false;
    // A lost agent's autopilot is still landing its vehicle.
    return autopilots_.disarmed(id) || n_.world_.truth(id).motors_stopped;
  }
  void actuate() override { autopilots_.actuate(n_.world_); }

 private:
  void on_setpoint(std::size_t i, const msg::SetpointCommand& c) {
    const vehicle::VehicleSetpoint sp = dds::setpoint_from_msg(c);
    const bool ok =
        usable(SetpointSample{sp.position_m, sp.velocity_m_s, sp.acceleration_m_s2, sp.yaw_rad});
    auto lock = n_.take_answer(i, c.tick(), c.flight_done());
    if (!lock.owns_lock()) return;
    // A rejected setpoint still answers the tick (the agent is alive): the
    // autopilot flies the last one.
    if (!ok) {
      if (n_.stats_.rejected_setpoints[n_.vehicles_[i].id]++ == 0)
        std::fprintf(stderr,
                     "continuum-sim: agent %d: rejected a setpoint with an infinite component at "
                     "t = %.3f s; counting further ones\n",
                     n_.vehicles_[i].id, n_.world_time_s_.load());
      return;
    }
    last_[i] = sp;
    fresh_[i] = true;
  }

  SimNode& n_;
  Autopilots autopilots_;
  std::vector<vehicle::VehicleSetpoint> last_;  ///< under mutex_
  std::vector<bool> fresh_;                     ///< last_[i] not yet given to the autopilot
  std::vector<std::unique_ptr<dds::Writer<msg::VehicleFrame, msg::VehicleFramePubSubType>>>
      odometry_;
  msg::VehicleFrame frame_;
  std::vector<std::unique_ptr<dds::Reader<msg::SetpointCommand, msg::SetpointCommandPubSubType>>>
      setpoints_;  ///< last: deleted first, as they call into the members above
};

std::unique_ptr<SimNode::Links> SimNode::make_links(double deadline_s) {
  if (cfg_.vehicle.interface == VehicleInterface::kPx4) return make_px4_links();
  if (cfg_.vehicle.interface == VehicleInterface::kSetpoint)
    return std::make_unique<SetpointLinks>(*this, deadline_s);
  return std::make_unique<MotorLinks>(*this, deadline_s);
}

}  // namespace continuum::sim

// SimNode's PX4 links (vehicle.interface = px4, docs/px4.md): each vehicle
// answers on PX4's uXRCE-DDS topics, types and QoS as a PX4 autopilot does,
// its offboard rules sim::Px4Vehicle's and its autopilot the setpoint
// interface's. One exchange per state period, as with the setpoint
// interface; a TrajectorySetpoint's timestamp is the stamp of the odometry
// it answers, which names its tick (vehicle::px4::tick_of_stamp).
#include <algorithm>
#include <cstdio>
#include <deque>

#include "continuum/dds/px4_types.hpp"
#include "continuum/node/px4_messages.hpp"
#include "continuum/sample_check.hpp"
#include "continuum/schedule.hpp"
#include "continuum/sim/autopilots.hpp"
#include "continuum/sim/px4_vehicle.hpp"
#include "sim_node.hpp"

namespace continuum::sim {

namespace vp = vehicle::px4;
namespace dp = dds::px4;

template <class L>
class SimNode::Px4Links final : public SimNode::Links {
 public:
  explicit Px4Links(SimNode& n) : n_(n), autopilots_(n.cfg_) {
    const Px4Params& p = n.cfg_.vehicle.px4;
    for (const Vehicle& v : n.vehicles_) {
      const bool deny = std::count(p.deny_arming.begin(), p.deny_arming.end(), v.id) > 0;
      std::optional<double> leave;
      if (p.leave_offboard_agent == v.id) leave = p.leave_offboard_at_s;
      rules_.emplace_back(n.cfg_.vehicle, deny, leave);
      system_id_.push_back(n.cfg_.px4_vehicle(v.id).system_id());
      const dp::Topics t(n.cfg_.px4_vehicle(v.id).ns, L::kStatusSuffix);
      odometry_.push_back(
          std::make_unique<Writer<typename L::VehicleOdometry, typename L::VehicleOdometryType>>(
              n.participant_, t.vehicle_odometry(), dds::Qos::kPx4Out));
      status_.push_back(
          std::make_unique<Writer<typename L::VehicleStatus, typename L::VehicleStatusType>>(
              n.participant_, t.vehicle_status(), dds::Qos::kPx4Out));
      acks_.push_back(std::make_unique<
                      Writer<typename L::VehicleCommandAck, typename L::VehicleCommandAckType>>(
          n.participant_, t.vehicle_command_ack(), dds::Qos::kPx4Out));
    }
    const std::size_t count = n.vehicles_.size();
    last_.resize(count);
    fresh_.assign(count, false);
    disarm_.assign(count, false);
    on_ground_.assign(count, true);
    shown_.assign(count, vp::Status{false, rules_.front().nav_state()});
    done_ = std::deque<std::atomic<bool>>(count);
    // Readers last: their callbacks index the vectors above, which must not move any more.
    for (std::size_t i = 0; i < count; ++i) {
      const dp::Topics t(n.cfg_.px4_vehicle(n.vehicles_[i].id).ns, L::kStatusSuffix);
      setpoints_.push_back(
          std::make_unique<
              Reader<typename L::TrajectorySetpoint, typename L::TrajectorySetpointType>>(
              n.participant_, t.trajectory_setpoint(), dds::Qos::kPx4In,
              [this, i](const typename L::TrajectorySetpoint& m) { on_setpoint(i, m); }));
      modes_.push_back(
          std::make_unique<
              Reader<typename L::OffboardControlMode, typename L::OffboardControlModeType>>(
              n.participant_, t.offboard_control_mode(), dds::Qos::kPx4In,
              [this, i](const typename L::OffboardControlMode& m) {
                std::lock_guard<std::mutex> lock(n_.mutex_);
                rules_[i].on_control_mode(n_.world_time_s_.load(), m.position() || m.velocity());
              }));
      commands_.push_back(
          std::make_unique<Reader<typename L::VehicleCommand, typename L::VehicleCommandType>>(
              n.participant_, t.vehicle_command(), dds::Qos::kPx4In,
              [this, i](const typename L::VehicleCommand& m) { on_command(i, m); }));
    }
  }

  bool exchange(std::uint64_t k) const override {
    return is_state_tick(k, n_.cfg_.sim.control_rate_hz, n_.cfg_.sim.mocap.rate_hz);
  }
  std::size_t matched(std::size_t i) const override {
    return static_cast<std::size_t>(std::min(odometry_[i]->matched(), setpoints_[i]->matched()));
  }
  // PX4's topics carry no DEADLINE.
  std::uint64_t deadlines_missed() const override { return 0; }
  void sense() override { autopilots_.sense(n_.world_); }
  // The status before the odometry: an agent reads them in this order.
  void publish(std::size_t i) override {
    const World& w = n_.world_;
    const std::uint64_t stamp = vp::tick_stamp_us(w.tick(), n_.cfg_.sim.control_rate_hz);
    vp::Status shown;
    {
      std::lock_guard<std::mutex> lock(n_.mutex_);
      shown = shown_[i];
    }
    status_[i]->write(dp::to_msg<typename L::VehicleStatus>(shown, stamp));
    dp::to_msg(vp::to_px4(autopilots_.odometry(n_.vehicles_[i].id), stamp), odometry_msg_);
    odometry_[i]->write(odometry_msg_);
  }
  bool fly(std::size_t i) override {
    const int id = n_.vehicles_[i].id;
    const double t = n_.world_.time_s();
    Px4Vehicle& r = rules_[i];
    r.tick(t, autopilots_.at(id).failsafe());
    if (const auto line = r.take_mode_line())
      std::fprintf(stderr, "continuum-sim: agent %d: PX4 left offboard at t = %.3f s: %s\n", id, t,
                   *line);
    if (fresh_[i] && r.takes_setpoints()) autopilots_.set_setpoint(id, last_[i], t);
    if (disarm_[i]) {
      vehicle::VehicleSetpoint off = last_[i];
      off.armed = false;
      autopilots_.set_setpoint(id, off, t);
      disarm_[i] = false;
    }
    fresh_[i] = false;
    on_ground_[i] = autopilots_.disarmed(id) ||
                    autopilots_.at(id).failsafe() == vehicle::Autopilot::kLanded ||
                    n_.world_.truth(id).on_ground;
    shown_[i] = vp::Status{r.armed(), r.nav_state()};
    done_[i].store(r.done());
    // A lost agent's autopilot is still landing its vehicle.
    return autopilots_.disarmed(id) || n_.world_.truth(id).motors_stopped;
  }
  void actuate() override { autopilots_.actuate(n_.world_); }

 private:
  template <class T, class Type>
  using Writer = dds::Writer<T, Type>;
  template <class T, class Type>
  using Reader = dds::Reader<T, Type>;

  void on_setpoint(std::size_t i, const typename L::TrajectorySetpoint& m) {
    const vehicle::VehicleSetpoint sp = vp::from_px4(dp::setpoint_from_msg(m), true);
    const bool ok =
        usable(SetpointSample{sp.position_m, sp.velocity_m_s, sp.acceleration_m_s2, sp.yaw_rad});
    const std::uint64_t tick = vp::tick_of_stamp(m.timestamp(), n_.cfg_.sim.control_rate_hz);
    auto lock = n_.take_answer(i, tick, done_[i].load());
    if (!lock.owns_lock()) return;
    if (!ok) {
      if (n_.stats_.rejected_setpoints[n_.vehicles_[i].id]++ == 0)
        std::fprintf(stderr,
                     "continuum-sim: agent %d: rejected a TrajectorySetpoint with an infinite "
                     "component at t = %.3f s; counting further ones\n",
                     n_.vehicles_[i].id, n_.world_time_s_.load());
      return;
    }
    last_[i] = sp;
    fresh_[i] = true;
  }

  void on_command(std::size_t i, const typename L::VehicleCommand& m) {
    // PX4 takes the commands for its own system id (or for all, 0).
    if (m.target_system() != 0 && static_cast<int>(m.target_system()) != system_id_[i]) return;
    const vp::Command c = dp::command_from_msg(m);
    vp::Result result;
    std::uint64_t stamp = 0;
    {
      std::lock_guard<std::mutex> lock(n_.mutex_);
      const double t = n_.world_time_s_.load();
      const bool was_armed = rules_[i].armed();
      result = rules_[i].on_command(c, t, on_ground_[i]);
      if (was_armed && !rules_[i].armed()) disarm_[i] = true;
      done_[i].store(rules_[i].done());
      stamp = vp::to_us(t);
      if (result != vp::Result::kAccepted)
        std::fprintf(stderr, "continuum-sim: agent %d: PX4 %s command %u at t = %.3f s\n",
                     n_.vehicles_[i].id, vp::to_string(result), c.command, t);
    }
    acks_[i]->write(dp::to_msg<typename L::VehicleCommandAck>(vp::Ack{c.command, result}, stamp,
                                                              system_id_[i]));
  }

  SimNode& n_;
  Autopilots autopilots_;
  std::vector<Px4Vehicle> rules_;                 ///< under mutex_
  std::vector<int> system_id_;                    ///< constant
  std::vector<vehicle::VehicleSetpoint> last_;    ///< under mutex_
  std::vector<bool> fresh_, disarm_, on_ground_;  ///< under mutex_
  std::vector<vp::Status> shown_;                 ///< under mutex_: the status published next
  std::deque<std::atomic<bool>> done_;            ///< the vehicle's flight is over
  typename L::VehicleOdometry odometry_msg_;
  std::vector<std::unique_ptr<Writer<typename L::VehicleOdometry, typename L::VehicleOdometryType>>>
      odometry_;
  std::vector<std::unique_ptr<Writer<typename L::VehicleStatus, typename L::VehicleStatusType>>>
      status_;
  std::vector<
      std::unique_ptr<Writer<typename L::VehicleCommandAck, typename L::VehicleCommandAckType>>>
      acks_;
  // Last: deleted first, as they call into the members above.
  std::vector<
      std::unique_ptr<Reader<typename L::TrajectorySetpoint, typename L::TrajectorySetpointType>>>
      setpoints_;
  std::vector<
      std::unique_ptr<Reader<typename L::OffboardControlMode, typename L::OffboardControlModeType>>>
      modes_;
  std::vector<std::unique_ptr<Reader<typename L::VehicleCommand, typename L::VehicleCommandType>>>
      commands_;
};

std::unique_ptr<SimNode::Links> SimNode::make_px4_links() {
  switch (cfg_.vehicle.px4.messages) {
    case Px4Messages::kV1_14:
      return std::make_unique<Px4Links<dp::V1_14>>(*this);
    case Px4Messages::kV1_16:
      return std::make_unique<Px4Links<dp::V1_16>>(*this);
    case Px4Messages::kV1_15:
      break;
  }
  return std::make_unique<Px4Links<dp::V1_15>>(*this);
}

}  // namespace continuum::sim

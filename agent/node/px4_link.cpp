#include "px4_link.hpp"

#include <chrono>
#include <cstdio>
#include <mutex>
#include <vector>

#include "continuum/agent/offboard.hpp"
#include "continuum/dds/px4_types.hpp"
#include "continuum/node/convert_roles.hpp"
#include "continuum/node/px4_messages.hpp"
#include "continuum/schedule.hpp"

namespace continuum::agent {

namespace {

namespace vp = vehicle::px4;
namespace dp = dds::px4;

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class L>
class Px4LinkOf final : public Px4Link {
 public:
  Px4LinkOf(dds::Participant& p, int id, const TeamConfig& cfg, TimeMode mode, OnFrame on_frame)
      : id_(id),
        rate_hz_(cfg.sim.control_rate_hz),
        state_rate_hz_(cfg.sim.mocap.rate_hz),
        system_id_(cfg.px4_vehicle(id).system_id()),
        realtime_(mode == TimeMode::kRealtime),
        offboard_(cfg.vehicle.px4),
        on_frame_(std::move(on_frame)) {
    const dp::Topics t(cfg.px4_vehicle(id).ns, L::kStatusSuffix);
    commands_ =
        std::make_unique<dds::Writer<typename L::VehicleCommand, typename L::VehicleCommandType>>(
            p, t.vehicle_command(), dds::Qos::kPx4In);
    modes_ = std::make_unique<
        dds::Writer<typename L::OffboardControlMode, typename L::OffboardControlModeType>>(
        p, t.offboard_control_mode(), dds::Qos::kPx4In);
    setpoints_ = std::make_unique<
        dds::Writer<typename L::TrajectorySetpoint, typename L::TrajectorySetpointType>>(
        p, t.trajectory_setpoint(), dds::Qos::kPx4In);
    // Readers last: their callbacks use everything above.
    acks_ = std::make_unique<
        dds::Reader<typename L::VehicleCommandAck, typename L::VehicleCommandAckType>>(
        p, t.vehicle_command_ack(), dds::Qos::kPx4Out,
        [this](const typename L::VehicleCommandAck& m) {
          if (static_cast<int>(m.target_system()) != system_id_ && m.target_system() != 0) return;
          std::lock_guard<std::mutex> lock(mutex_);
          offboard_.on_ack(dp::ack_from_msg(m));
        });
    status_ =
        std::make_unique<dds::Reader<typename L::VehicleStatus, typename L::VehicleStatusType>>(
            p, t.vehicle_status(), dds::Qos::kPx4Out, [this](const typename L::VehicleStatus& m) {
              std::lock_guard<std::mutex> lock(mutex_);
              offboard_.on_status(dp::status_from_msg(m));
            });
    odometry_ =
        std::make_unique<dds::Reader<typename L::VehicleOdometry, typename L::VehicleOdometryType>>(
            p, t.vehicle_odometry(), dds::Qos::kPx4Out,
            [this](const typename L::VehicleOdometry& m) { on_odometry(m); });
  }
  ~Px4LinkOf() override {
    odometry_.reset();
    status_.reset();
    acks_.reset();
  }

  int matched() const override { return odometry_->matched(); }

  void answer(std::uint64_t tick, double t_s, const vehicle::VehicleSetpoint& sp,
              bool again) override {
    const std::uint64_t stamp = vp::tick_stamp_us(tick, rate_hz_);
    std::vector<vp::Command> commands;
    bool streaming = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!again) commands = offboard_.step(t_s, sp.armed);
      streaming = offboard_.streaming();
    }
    send(commands, stamp);
    if (!streaming) return;
    modes_->write(dp::offboard_control_mode<L>(stamp));
    setpoints_->write(dp::to_msg<typename L::TrajectorySetpoint>(vp::to_px4(sp, stamp)));
  }

  bool down(double wall_s) override {
    std::vector<vp::Command> commands;
    std::optional<std::string> line;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (realtime_) commands = offboard_.check(wall_s);
      line = offboard_.take_failure_line();
    }
    send(commands, vp::to_us(wall_s));
    if (line) std::fprintf(stderr, "continuum-agent %d: %s\n", id_, line->c_str());
    return failed();
  }
  bool failed() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return offboard_.failed();
  }
  void land(double t_s) override {
    send({vp::Command{vp::kCmdNavLand, 0.0f, 0.0f}}, vp::to_us(t_s));
  }

 private:
  void send(const std::vector<vp::Command>& commands, std::uint64_t stamp) {
    // PX4's target is its MAV_SYS_ID; the companion computer calls itself
    // the same system (its component differs in a real setup, docs/px4.md).
    for (const vp::Command& c : commands)
      commands_->write(dp::to_msg<typename L::VehicleCommand>(c, stamp, system_id_, system_id_));
  }

  void on_odometry(const typename L::VehicleOdometry& m) {
    const vp::Odometry o = dp::odometry_from_msg(m);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // The loss rule runs on the wall clock in real time only (check()).
      offboard_.on_odometry(wall_now_s());
    }
    // A simulated PX4 stamps its odometry on state ticks; a real one at its
    // own rate: the team steps on the state tick a sample falls in (a
    // repeated tick is answered again, FrameOrder).
    const std::uint64_t tick =
        last_state_tick(vp::tick_of_stamp(o.timestamp_us, rate_hz_), rate_hz_, state_rate_hz_);
    const double t_s = static_cast<double>(tick) / rate_hz_;
    dds::to_msg(tick, t_s, vp::from_px4(o), 0, frame_);
    on_frame_(frame_);
  }

  int id_;
  double rate_hz_;
  double state_rate_hz_;
  int system_id_;
  bool realtime_;
  mutable std::mutex mutex_;
  Offboard offboard_;  ///< under mutex_
  OnFrame on_frame_;
  msg::VehicleFrame frame_;  ///< odometry thread
  std::unique_ptr<dds::Writer<typename L::VehicleCommand, typename L::VehicleCommandType>>
      commands_;
  std::unique_ptr<dds::Writer<typename L::OffboardControlMode, typename L::OffboardControlModeType>>
      modes_;
  std::unique_ptr<dds::Writer<typename L::TrajectorySetpoint, typename L::TrajectorySetpointType>>
      setpoints_;
  std::unique_ptr<dds::Reader<typename L::VehicleCommandAck, typename L::VehicleCommandAckType>>
      acks_;
  std::unique_ptr<dds::Reader<typename L::VehicleStatus, typename L::VehicleStatusType>> status_;
  std::unique_ptr<dds::Reader<typename L::VehicleOdometry, typename L::VehicleOdometryType>>
      odometry_;
};

}  // namespace

std::unique_ptr<Px4Link> make_px4_link(dds::Participant& p, int id, const TeamConfig& cfg,
                                       TimeMode mode, Px4Link::OnFrame on_frame) {
  switch (cfg.vehicle.px4.messages) {
    case Px4Messages::kV1_14:
      return std::make_unique<Px4LinkOf<dp::V1_14>>(p, id, cfg, mode, std::move(on_frame));
    case Px4Messages::kV1_16:
      return std::make_unique<Px4LinkOf<dp::V1_16>>(p, id, cfg, mode, std::move(on_frame));
    case Px4Messages::kV1_15:
      break;
  }
  return std::make_unique<Px4LinkOf<dp::V1_15>>(p, id, cfg, mode, std::move(on_frame));
}

}  // namespace continuum::agent

#include "agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "continuum/dds/deadlines.hpp"
#include "continuum/dds/topics.hpp"
#include "continuum/node/convert_roles.hpp"

namespace continuum::agent {

namespace {
using Clock = std::chrono::steady_clock;

double wall_now_s() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
constexpr auto kTurn = std::chrono::duration<double>(Supervisor::kTurn_s);
}  // namespace

AgentNode::AgentNode(dds::Participant& participant, int id, const TeamConfig& cfg,
                     const AgentNodeOptions& opt)
    : id_(id),
      cfg_(cfg),
      stack_(id, cfg),
      sup_(id, cfg, opt.time_mode, opt.neighbor_wait_s, opt.sim_silence_s),
      participant_(participant),
      sensor_gate_(cfg.faults.samples),
      link_cut_at_s_(opt.link_cut_at_s) {
  const double lease_s = cfg.faults.liveliness_lease_s;
  // Every periodic stream carries a DEADLINE (wall clock) sized to its rate,
  // the same on both ends so that they match (docs/topics.md); the 400 Hz
  // sensor and command streams only in real time, as the simulator's.
  const double control_deadline = dds::vehicle_link_deadline_s(cfg, opt.time_mode);
  const double state_deadline = dds::state_deadline_s(cfg);
  // The simulator and teammates learn that this process died within one lease.
  alive_ = std::make_unique<dds::AliveToken>(participant_, dds::topics::alive(id), lease_s);
  const bool px4 = cfg.vehicle.interface == VehicleInterface::kPx4;
  if (cfg.vehicle.interface == VehicleInterface::kSetpoint)
    setpoint_ = std::make_unique<dds::Writer<msg::SetpointCommand, msg::SetpointCommandPubSubType>>(
        participant_, dds::topics::setpoint(id), dds::Qos::kStream,
        dds::Watch{control_deadline, {}});
  else if (!px4)
    command_ = std::make_unique<dds::Writer<msg::MotorCommand, msg::MotorCommandPubSubType>>(
        participant_, dds::topics::command(id), dds::Qos::kStream,
        dds::Watch{control_deadline, {}});
  state_ = std::make_unique<dds::Writer<msg::AgentState, msg::AgentStatePubSubType>>(
      participant_, dds::topics::state(id), dds::Qos::kLossless, dds::Watch{state_deadline, {}});
  // One reader per teammate topic: local communication is enforced by what
  // this process subscribes to, not by filtering.
  auto read_teammate = [&](int j, auto& readers) {
    readers.push_back(std::make_unique<dds::Reader<msg::AgentState, msg::AgentStatePubSubType>>(
        participant_, dds::topics::state(j), dds::Qos::kLossless,
        [this, j](const msg::AgentState& s) {
          const StateSample sample = dds::state_sample_from_msg(s);
          std::lock_guard<std::mutex> lock(mutex_);
          act(sup_.state(j, s.tick(), sample, s.config_fingerprint()), 0.0);
          cv_.notify_all();
        },
        dds::Watch{state_deadline, [this, j] {
                     std::lock_guard<std::mutex> lock(mutex_);
                     sup_.state_deadline(j);
                   }}));
    watches_.push_back(std::make_unique<dds::AliveWatch>(
        participant_, dds::topics::alive(j), lease_s, [this, j](bool alive) {
          std::lock_guard<std::mutex> lock(mutex_);
          sup_.token(j, alive, wall_now_s());
          if (!alive)
            std::fprintf(stderr, "continuum-agent %d: agent %d: liveliness lost (%.3f s lease)\n",
                         id_, j, cfg_.faults.liveliness_lease_s);
          cv_.notify_all();
        }));
  };
  for (int j : sup_.in_neighbours()) read_teammate(j, neighbors_);
  for (int l : sup_.other_leaders()) read_teammate(l, leaders_);
  mission_ = std::make_unique<dds::Reader<msg::MissionCommand, msg::MissionCommandPubSubType>>(
      participant_, dds::topics::mission(), dds::Qos::kLatched,
      [this](const msg::MissionCommand& c) {
        const MissionOrder m{c.takeoff_time_s(), c.mission_start_time_s(), c.land_now(),
                             c.config_fingerprint()};
        std::lock_guard<std::mutex> lock(mutex_);
        act(sup_.mission(m), 0.0);
        cv_.notify_all();
      });
  auto frame_deadline = [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    sup_.frame_deadline();
  };
  if (px4)
    px4_ = make_px4_link(participant_, id, cfg, opt.time_mode,
                         [this](const msg::VehicleFrame& f) { on_frame(f); });
  else if (setpoint_interface())
    vehicle_ = std::make_unique<dds::Reader<msg::VehicleFrame, msg::VehicleFramePubSubType>>(
        participant_, dds::topics::odometry(id), dds::Qos::kStream,
        [this](const msg::VehicleFrame& f) { on_frame(f); },
        dds::Watch{control_deadline, frame_deadline});
  else
    sensors_ = std::make_unique<dds::Reader<msg::SensorFrame, msg::SensorFramePubSubType>>(
        participant_, dds::topics::sensors(id), dds::Qos::kStream,
        [this](const msg::SensorFrame& f) { on_frame(f); },
        dds::Watch{control_deadline, frame_deadline});
  auto sim_token = [this](bool alive) {
    std::lock_guard<std::mutex> lock(mutex_);
    sup_.sim_token(alive, wall_now_s());
    cv_.notify_all();
  };
  sim_alive_ =
      std::make_unique<dds::AliveWatch>(participant_, dds::topics::sim_alive(), lease_s, sim_token);
}

AgentNode::~AgentNode() {
  px4_.reset();
  sensors_.reset();
  vehicle_.reset();
  sim_alive_.reset();
  mission_.reset();
  neighbors_.clear();
  leaders_.clear();
  watches_.clear();
}

void AgentNode::on_frame(const Frame& f) {
  frames_seen_.fetch_add(1);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Inline when nothing can make the step wait and there is no backlog:
    // saves a thread hop per tick on the lockstep critical path. Otherwise
    // the run() thread takes it, so waiting never blocks Fast DDS's receive
    // thread.
    if (!(frames_.empty() && running_ && sup_.steps_at_once(tick_of(f), wall_now_s()))) {
      frames_.push_back(f);
      cv_.notify_all();
      return;
    }
  }
  handle(f);
}

void AgentNode::act(const std::vector<Action>& actions, double t_s) {
  for (const Action& a : actions) {
    std::visit(Overloaded{
                   [&](const StartMission& m) { stack_.start_mission(m.start_time_s); },
                   [&](const TakeOff&) { stack_.takeoff(); },
                   [&](const Land&) { stack_.land(); },
                   [&](const LeaderLost&) { stack_.abort_plan(); },
                   [&](const GuardTrip&) { stack_.abort_plan(); },
                   [&](const DropNeighbour& d) { stack_.on_neighbor_lost(d.id); },
                   [&](const FeedNeighbour& n) { stack_.on_neighbor(n.state); },
                   [&](const RejectState& r) {
                     if (r.first)
                       std::fprintf(stderr,
                                    "continuum-agent %d: rejected a state on %s (id field %d): "
                                    "%s; counting further ones\n",
                                    id_, dds::topics::state(r.from).c_str(), r.claimed_id,
                                    to_string(r.reason));
                   },
                   [&](const LateMismatch&) {},
                   [&](const RefuseMission&) { cv_.notify_all(); },
               },
               a);
    if (const auto line = sup_.line(a, t_s))
      std::fprintf(stderr, "continuum-agent %d: %s\n", id_, line->c_str());
  }
}

void AgentNode::step(const Frame& f) {
  const double t = time_of(f);
  const std::uint64_t tick = tick_of(f);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    while (sup_.awaits_mission() && !stop_->load()) cv_.wait_for(lock, kTurn);
    // Woken by samples and token changes, and by the supervisor's turn.
    sup_.begin_wait(tick, wall_now_s());
    while (const auto wait_s = sup_.keep_waiting(wall_now_s()))
      cv_.wait_for(lock, std::chrono::duration<double>(*wait_s));
    act(sup_.step(tick, t, stack_.mode()), t);
  }
  if (const auto* sensors = std::get_if<msg::SensorFrame>(&f)) {
    take_sensors(*sensors);
    last_cmd_ = stack_.update(t, last_imu_);
  } else {
    const auto& vehicle = std::get<msg::VehicleFrame>(f);
    last_setpoint_ = stack_.update(t, dds::odometry_from_msg(vehicle));
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    act(sup_.guard(stack_.mode(), stack_.status().plan_time_s, stack_.status().position_m), t);
  }
  // The state goes out before the answer: the simulator starts the next tick
  // only after every answer, so neighbours' states of tick k precede tick k+1.
  if (sup_.state_tick(tick)) publish_state(tick);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sup_.finish(tick, stack_.mission_complete());
  }
  write_answer(tick);
}

void AgentNode::write_answer(std::uint64_t tick, bool again) {
  const bool done = [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    return sup_.done();
  }();
  if (px4_)
    px4_->answer(tick, static_cast<double>(tick) / cfg_.sim.control_rate_hz, last_setpoint_, again);
  else if (setpoint_) {
    msg::SetpointCommand out = dds::to_msg(tick, last_setpoint_);
    out.flight_done(done);
    setpoint_->write(out);
  } else {
    msg::MotorCommand out = dds::to_msg(tick, last_cmd_);
    out.flight_done(done);
    command_->write(out);
  }
}

void AgentNode::take_sensors(const msg::SensorFrame& f) {
  const int n = std::min<int>(f.mocap_count(), static_cast<int>(f.mocap().size()));
  if (f.mocap_count() > f.mocap().size()) sensor_gate_.mocap_overflow();
  for (int i = 0; i < n; ++i) {
    const MocapSample m = dds::from_msg(f.mocap()[i]);
    if (sensor_gate_.mocap(m, f.time_s())) stack_.on_mocap(m);
  }
  if (const auto a = sensor_gate_.attitude(dds::attitude_from_msg(f))) stack_.on_attitude(*a);
  last_imu_ = sensor_gate_.imu(dds::imu_from_msg(f));
}

void AgentNode::publish_state(std::uint64_t tick) {
  const AgentStatus& s = stack_.status();
  state_msg_.id(id_);
  state_msg_.tick(tick);
  dds::to_msg(s, state_msg_);
  state_msg_.mission_complete(stack_.mission_complete());
  state_msg_.config_fingerprint(cfg_.fingerprint);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Supervisor::Report r = sup_.report();
    state_msg_.link_lost(static_cast<std::uint32_t>(r.link_lost));
    state_msg_.deadlines_missed(static_cast<std::uint32_t>(r.deadlines_missed()));
    state_msg_.rejected_samples(
        static_cast<std::uint32_t>(r.state_rejects.total() + sensor_gate_.rejects().total()));
    state_msg_.guard_breaches(sup_.guard_breaches());
    state_msg_.guard_tripped(sup_.guard_tripped());
  }
  if (state_msg_.stamp_s() < link_cut_at_s_) state_->write(state_msg_);
}

void AgentNode::handle(const Frame& f) {
  std::lock_guard<std::mutex> step_lock(step_mutex_);
  const FrameOrder::Verdict v = order_.classify(tick_of(f));
  if (v == FrameOrder::Verdict::kStep)
    step(f);
  else if (v == FrameOrder::Verdict::kAnswerAgain)
    write_answer(tick_of(f), true);
}

void AgentNode::run(const std::atomic<bool>& stop) {
  stop_ = &stop;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = true;
    sup_.start(wall_now_s(), frames_seen_.load());
  }
  bool failsafe = false;
  while (!stop.load()) {
    Frame f;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto turn = sup_.turn(wall_now_s(), frames_seen_.load(), vehicle_link_matched());
      failsafe = turn == Supervisor::Turn::kFailsafe;
      if (turn != Supervisor::Turn::kGoOn || (px4_ && px4_->down(wall_now_s()))) break;
      if (!cv_.wait_for(lock, kTurn, [&] { return !frames_.empty(); })) {
        if (sup_.idle(wall_now_s(), frames_seen_.load())) return;
        continue;
      }
      f = frames_.front();
      frames_.pop_front();
    }
    handle(f);
    // After the step: it may have waited (bounded) for in-neighbours while
    // the simulator went on sending frames.
    std::lock_guard<std::mutex> lock(mutex_);
    sup_.stepped(wall_now_s(), frames_seen_.load());
  }
  if (failsafe) {
    // Nothing ticks any more; on a real vehicle this is the onboard failsafe.
    std::lock_guard<std::mutex> step_lock(step_mutex_);
    stack_.failsafe();
    if (px4_) px4_->land(stack_.status().stamp_s);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = false;
}

}  // namespace continuum::agent

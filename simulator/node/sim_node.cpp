#include "sim_node.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

#include "continuum/dds/deadlines.hpp"
#include "continuum/dds/topics.hpp"
#include "continuum/node/convert_roles.hpp"
#include "continuum/schedule.hpp"
#include "continuum/sim/lost_vehicle.hpp"
#include "continuum/team.hpp"

namespace continuum::sim {

namespace {

std::vector<std::pair<int, Vec3>> initial_positions(const TeamConfig& cfg) {
  std::vector<std::pair<int, Vec3>> out;
  const auto start = start_positions(cfg);
  for (const auto& a : cfg.agents) out.emplace_back(a.id, start.at(a.id));
  return out;
}

using Clock = std::chrono::steady_clock;

double wall_s(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

Clock::time_point wall_at(double t_s) {
  return Clock::time_point(
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s)));
}

}  // namespace

SimNode::SimNode(const TeamConfig& cfg, const SimNodeOptions& opt)
    : cfg_(cfg),
      opt_(opt),
      world_(cfg.sim, initial_positions(cfg)),
      participant_(opt.domain_id, "continuum-sim", opt.security_dir),
      round_(cfg.agents.size(), opt.time_mode, health_limits(cfg.faults, opt.time_mode),
             opt.lockstep_timeout_s) {
  alive_ = std::make_unique<dds::AliveToken>(participant_, dds::topics::sim_alive(),
                                             cfg.faults.liveliness_lease_s);
  for (const AgentSpec& a : cfg.agents) vehicles_.push_back(Vehicle{a.id, nullptr});
  // Every periodic stream carries a DEADLINE sized to its rate, the same on
  // both ends so that they match (the vehicle links in real time only).
  links_ = make_links(dds::vehicle_link_deadline_s(cfg, opt.time_mode));
  for (std::size_t i = 0; i < vehicles_.size(); ++i)
    vehicles_[i].alive = std::make_unique<dds::AliveWatch>(
        participant_, dds::topics::alive(vehicles_[i].id), cfg.faults.liveliness_lease_s,
        [this, i](bool alive) { on_liveliness(i, alive); });
  truth_ = std::make_unique<dds::Writer<msg::GroundTruth, msg::GroundTruthPubSubType>>(
      participant_, dds::topics::ground_truth(), dds::Qos::kLossless,
      dds::Watch{dds::state_deadline_s(cfg), {}});
  mission_ = std::make_unique<dds::Reader<msg::MissionCommand, msg::MissionCommandPubSubType>>(
      participant_, dds::topics::mission(), dds::Qos::kLatched,
      [this](const msg::MissionCommand& m) {
        mission_start_s_.store(m.mission_start_time_s());
        have_mission_.store(true);
        cv_.notify_all();
      });
  make_fault_link();
}

SimNode::~SimNode() {
  // Readers call back into this object: delete them before anything else goes.
  faults_.reset();
  mission_.reset();
  links_.reset();
  for (auto& v : vehicles_) v.alive.reset();
}

double SimNode::now_s() const { return wall_s(Clock::now()); }

std::unique_lock<std::mutex> SimNode::take_answer(std::size_t index, std::uint64_t tick,
                                                  bool flight_done) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!round_.answer(index, tick, flight_done, now_s())) {
    lock.unlock();
    return lock;
  }
  cv_.notify_all();
  return lock;
}

void SimNode::on_liveliness(std::size_t index, bool alive) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Before the first tick a lost token is a process that has not started
  // properly; wait_for_team reports that. Once flying, the round decides.
  if (!round_.token(index, alive, now_s())) return;
  std::fprintf(stderr, "continuum-sim: agent %d: liveliness lost (%.3f s lease)\n",
               vehicles_[index].id, cfg_.faults.liveliness_lease_s);
  cv_.notify_all();
}

void SimNode::on_command_deadline(std::size_t index) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!round_.deadline_counts(index)) return;
  const int id = vehicles_[index].id;
  // In real time the vehicle flies on its last command meanwhile, for the
  // ESCs' timeout at most; say so once. In lockstep the tick simply waits.
  if (++stats_.command_deadlines_missed[id] == 1 && realtime())
    std::fprintf(stderr,
                 "continuum-sim: agent %d: no motor command within its %.4f s DEADLINE at t = "
                 "%.3f s: holding its last command (for %.3f s at most)\n",
                 id, dds::control_deadline_s(cfg_, TimeMode::kRealtime), world_time_s_.load(),
                 cfg_.vehicle.command_timeout_s);
}

void SimNode::say_lost(const std::vector<AgentsHealth::Lost>& lost) const {
  for (const AgentsHealth::Lost& l : lost)
    std::fprintf(stderr, "continuum-sim: agent %d %s, silent for %.3f s\n", vehicles_[l.index].id,
                 l.reason == AgentsHealth::Loss::kLiveliness ? "lost its liveliness"
                 : l.reason == AgentsHealth::Loss::kExited   ? "ended (the launcher saw it)"
                                                             : "hung",
                 l.silent_s);
}

void SimNode::handle_lost_vehicles() {
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    if (!round_.lost(i) || v.lost_handled) continue;
    v.lost_handled = true;
    const double t = world_.time_s();
    stats_.lost_agents[v.id] = t;
    if (lose_vehicle(world_, v.id, cfg_.vehicle.interface) == LostVehicleAction::kMotorsStopped)
      std::fprintf(stderr, "continuum-sim: agent %d lost at t = %.3f s: motors stopped\n", v.id, t);
    else
      std::fprintf(stderr,
                   "continuum-sim: agent %d lost at t = %.3f s: its autopilot holds after %.3f s "
                   "without a setpoint, then lands\n",
                   v.id, t, cfg_.vehicle.setpoint_timeout_s);
  }
}

bool SimNode::wait_for_team(const std::atomic<bool>& stop) {
  auto last_report = Clock::now();
  for (;;) {
    if (stop.load()) return false;
    bool ready = have_mission_.load() || realtime();
    for (std::size_t i = 0; i < vehicles_.size(); ++i) ready = ready && links_->matched(i) > 0;
    const bool truth_ready = truth_->matched() >= opt_.truth_readers;
    if (ready && truth_ready) return true;
    if (Clock::now() - last_report > std::chrono::seconds(5)) {
      last_report = Clock::now();
      std::string missing;
      for (std::size_t i = 0; i < vehicles_.size(); ++i)
        if (links_->matched(i) == 0) missing += " " + std::to_string(vehicles_[i].id);
      std::fprintf(stderr, "continuum-sim: waiting for%s%s%s\n",
                   missing.empty() ? "" : (" agents" + missing).c_str(),
                   truth_ready ? "" : " (a ground-truth reader)",
                   have_mission_.load() || realtime() ? "" : " (and the mission command)");
    }
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(20));
  }
}

void SimNode::publish_frames() {
  // Nobody reads a lost vehicle's frames any more; writing them would only
  // fill a dead process's shared-memory port.
  for (std::size_t i = 0; i < vehicles_.size(); ++i)
    if (!vehicles_[i].lost_handled) links_->publish(i);
}

void SimNode::publish_truth() {
  truth_msg_.tick(world_.tick());
  truth_msg_.time_s(world_.time_s());
  truth_msg_.contacts(static_cast<std::uint32_t>(world_.contacts().size()));
  auto& out = truth_msg_.vehicles();
  out.resize(vehicles_.size());
  for (std::size_t i = 0; i < vehicles_.size(); ++i)
    dds::to_msg(world_.truth(vehicles_[i].id), out[i]);
  truth_->write(truth_msg_);
}

bool SimNode::wait_for_answers(std::unique_lock<std::mutex>& lock, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    LockstepRound::Decision d = round_.look(now_s());
    say_lost(d.lost);  // on every wake-up: a liveliness loss notifies
    if (d.step == LockstepRound::Step::kAdvance) return true;
    if (d.step == LockstepRound::Step::kGiveUp) {
      for (std::size_t i : d.unresponsive) stats_.unresponsive.push_back(vehicles_[i].id);
      return false;
    }
    if (d.step == LockstepRound::Step::kResend) {
      lock.unlock();
      publish_frames();
      lock.lock();
    }
    cv_.wait_until(lock, wall_at(d.wake_s));
  }
  return true;
}

bool SimNode::run(const std::atomic<bool>& stop) {
  if (!wait_for_team(stop)) return true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    round_.start(now_s());
  }
  const double rate = cfg_.sim.control_rate_hz;
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto wall0 = Clock::now();
  std::vector<bool> down(vehicles_.size());
  bool ok = true;
  while (!stop.load()) {
    const std::uint64_t k = world_.tick();
    if (opt_.max_sim_time_s > 0 && world_.time_s() >= opt_.max_sim_time_s) break;
    if (faults_ && !hold_for_faults(stop)) {
      ok = false;
      break;
    }
    const bool exchange = links_->exchange(k);
    if (exchange) {
      std::lock_guard<std::mutex> lock(mutex_);
      round_.begin(k);
    }
    world_time_s_.store(world_.time_s());
    // States go out at the mocap rate.
    if (is_state_tick(k, rate, cfg_.sim.mocap.rate_hz)) publish_truth();
    links_->sense();
    const auto sent = Clock::now();
    if (exchange) publish_frames();
    std::unique_lock<std::mutex> lock(mutex_);
    if (exchange) round_.sent(wall_s(sent));
    if (realtime()) {
      const auto deadline = wall0 + std::chrono::duration_cast<Clock::duration>(period * (k + 1));
      cv_.wait_until(lock, deadline, [&] { return stop.load(); });
      if (exchange) stats_.late_commands += round_.missing().size();
      say_lost(round_.check(now_s()));
    } else if (exchange && !wait_for_answers(lock, stop)) {
      ok = false;
      break;
    }
    if (stop.load()) break;
    if (exchange) {
      ++stats_.exchanges;
      if (!realtime())
        stats_.roundtrip_us.push_back(static_cast<float>(
            std::chrono::duration<double, std::micro>(Clock::now() - sent).count()));
    }
    for (std::size_t i = 0; i < vehicles_.size(); ++i) down[i] = links_->fly(i);
    handle_lost_vehicles();
    if (round_.all_done(down)) {
      round_.finish();
      stats_.flight_done = true;
      break;
    }
    lock.unlock();
    links_->actuate();
    world_.step();
    stats_.ticks++;
    // One progress line a user (and a test) can wait for: the plan begins now.
    if (!mission_announced_ && have_mission_.load() && world_.time_s() >= mission_start_s_.load()) {
      mission_announced_ = true;
      std::fprintf(stderr, "continuum-sim: mission started at t = %.3f s (simulated)\n",
                   world_.time_s());
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    round_.finish();
  }
  stats_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  // Offered deadlines of the flight only: an idle stream after it misses them.
  stats_.sensor_deadlines_missed += links_->deadlines_missed();
  // The flight is over but the team may still be reading: stay until stopped.
  while (stats_.flight_done && !stop.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  stats_.sim_time_s = world_.time_s();
  stats_.contacts = world_.contacts().size();
  stats_.crashes.clear();
  for (const auto& v : vehicles_) {
    if (world_.truth(v.id).crashed) stats_.crashes.push_back(v.id);
    stats_.mocap_lost[v.id] = world_.sensors(v.id).mocap_lost_total;
  }
  return ok;
}

SimStats SimNode::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace continuum::sim

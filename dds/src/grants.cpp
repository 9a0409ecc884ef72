#include "continuum/dds/grants.hpp"

#include <algorithm>

#include "continuum/dds/topics.hpp"

namespace continuum::dds {

namespace {

void tidy(std::vector<std::string>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

Grant tidied(Grant g) {
  tidy(g.publish);
  tidy(g.subscribe);
  return g;
}

}  // namespace

Grant agent_grant(const TeamConfig& cfg, int id) {
  const AgentSpec& me = cfg.agent(id);
  const bool setpoint = cfg.vehicle.interface == VehicleInterface::kSetpoint;
  Grant g{
      agent_identity(id),
      {setpoint ? topics::setpoint(id) : topics::command(id), topics::state(id), topics::alive(id)},
      {setpoint ? topics::odometry(id) : topics::sensors(id), topics::sim_alive(),
       topics::mission()}};
  std::vector<int> peers = me.role == Role::kFollower ? me.neighbors : std::vector<int>{};
  for (int l : cfg.leader_ids()) peers.push_back(l);
  for (int j : peers) {
    if (j == id) continue;
    g.subscribe.push_back(topics::state(j));
    g.subscribe.push_back(topics::alive(j));
  }
  return tidied(std::move(g));
}

Grant sim_grant(const TeamConfig& cfg) {
  Grant g{kSimIdentity,
          {topics::ground_truth(), topics::sim_alive(), topics::fault_notice()},
          {topics::mission(), topics::launch_evidence()}};
  const bool setpoint = cfg.vehicle.interface == VehicleInterface::kSetpoint;
  for (const AgentSpec& a : cfg.agents) {
    g.publish.push_back(setpoint ? topics::odometry(a.id) : topics::sensors(a.id));
    g.subscribe.push_back(setpoint ? topics::setpoint(a.id) : topics::command(a.id));
    g.subscribe.push_back(topics::alive(a.id));
  }
  return tidied(std::move(g));
}

Grant monitor_grant(const TeamConfig& cfg) {
  Grant g{kMonitorIdentity, {}, {topics::ground_truth(), topics::mission()}};
  for (const AgentSpec& a : cfg.agents) {
    g.subscribe.push_back(topics::state(a.id));
    g.subscribe.push_back(topics::alive(a.id));
  }
  return tidied(std::move(g));
}

Grant operator_grant(const TeamConfig& cfg) {
  Grant g{
      kOperatorIdentity, {topics::mission(), topics::launch_evidence()}, {topics::fault_notice()}};
  for (const AgentSpec& a : cfg.agents) g.subscribe.push_back(topics::state(a.id));
  return tidied(std::move(g));
}

std::vector<Grant> team_grants(const TeamConfig& cfg) {
  std::vector<Grant> out;
  for (const AgentSpec& a : cfg.agents) out.push_back(agent_grant(cfg, a.id));
  out.push_back(sim_grant(cfg));
  out.push_back(monitor_grant(cfg));
  out.push_back(operator_grant(cfg));
  return out;
}

}  // namespace continuum::dds

#include "continuum/agent/state_sync.hpp"

#include <algorithm>

namespace continuum::agent {

void StateSync::heard(int j, std::uint64_t tick, double stamp_s,
                      const Eigen::VectorXd& position_m) {
  queue_[j].push_back({j, tick, stamp_s, position_m});
  auto [it, fresh] = newest_tick_.try_emplace(j, tick);
  if (!fresh) it->second = std::max(it->second, tick);
  dead_.erase(j);
  tokens_.erase(j);
}

void StateSync::token_lost(int j, double now_s) {
  tokens_.try_emplace(j, confirm_s_).first->second.lost(now_s);
}

void StateSync::token_regained(int j) {
  tokens_.erase(j);
  dead_.erase(j);
}

bool StateSync::ready(std::uint64_t up_to_tick, double now_s) {
  for (const auto& [j, token] : tokens_)
    if (token.dead(now_s)) dead_.insert(j);
  for (int j : awaited_) {
    if (dead_.count(j)) continue;
    auto it = newest_tick_.find(j);
    if (it == newest_tick_.end() || it->second < up_to_tick) return false;
  }
  return true;
}

std::vector<int> StateSync::give_up(std::uint64_t up_to_tick) {
  std::vector<int> missing;
  for (int j : awaited_) {
    if (dead_.count(j)) continue;
    auto it = newest_tick_.find(j);
    if (it == newest_tick_.end() || it->second < up_to_tick) missing.push_back(j);
  }
  dead_.insert(missing.begin(), missing.end());
  return missing;
}

std::vector<StateSync::Heard> StateSync::release(std::optional<std::uint64_t> up_to_tick) {
  std::vector<Heard> out;
  for (auto& [j, q] : queue_) {
    auto end = q.begin();
    while (end != q.end() && (!up_to_tick || end->tick <= *up_to_tick)) ++end;
    out.insert(out.end(), std::make_move_iterator(q.begin()), std::make_move_iterator(end));
    q.erase(q.begin(), end);
  }
  return out;
}

}  // namespace continuum::agent

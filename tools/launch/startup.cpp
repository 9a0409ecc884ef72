#include "startup.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace continuum::launch {

AgentStartup startup_of(int id, const Child* c, bool matched) {
  if (!c) return {id, AgentStage::kNotStarted, {}};
  if (!c->running()) return {id, AgentStage::kExited, c->status().describe()};
  return {id, matched ? AgentStage::kMatched : AgentStage::kUp, {}};
}

bool ready(const StartupState& s) {
  return s.monitor.stage == AgentStage::kMatched && agents_matched(s) == s.agents.size();
}

std::size_t agents_up(const StartupState& s) {
  return static_cast<std::size_t>(std::count_if(
      s.agents.begin(), s.agents.end(),
      [](const auto& a) { return a.stage == AgentStage::kUp || a.stage == AgentStage::kMatched; }));
}

std::size_t agents_matched(const StartupState& s) {
  return static_cast<std::size_t>(
      std::count_if(s.agents.begin(), s.agents.end(),
                    [](const auto& a) { return a.stage == AgentStage::kMatched; }));
}

namespace {

std::string lacks(const AgentStartup& a) {
  switch (a.stage) {
    case AgentStage::kUp:
      return "not matched";
    case AgentStage::kNotStarted:
      return "not started";
    case AgentStage::kExited:
      return a.exit;
    case AgentStage::kMatched:
      break;
  }
  return {};
}

}  // namespace

std::string missing_list(const StartupState& s, std::size_t max_ids) {
  // What each lacks, the mildest first: a slow match is the usual case.
  std::vector<std::pair<std::string, std::vector<int>>> groups = {{"not matched", {}},
                                                                  {"not started", {}}};
  for (const auto& a : s.agents) {
    if (a.stage == AgentStage::kMatched) continue;
    const std::string label = lacks(a);
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const auto& grp) { return grp.first == label; });
    if (g == groups.end()) g = groups.insert(groups.end(), {label, {}});
    g->second.push_back(a.id);
  }
  std::string out;
  auto add = [&out](const std::string& item) { out += (out.empty() ? "" : ", ") + item; };
  std::size_t listed = 0;
  for (const auto& [label, ids] : groups) {
    if (ids.empty()) continue;
    std::string g;
    std::size_t shown = 0;
    for (int id : ids) {
      if (max_ids != 0 && listed == max_ids) break;
      g += (shown ? " " : "") + std::to_string(id);
      ++shown;
      ++listed;
    }
    if (const std::size_t rest = ids.size() - shown; rest > 0)
      g += (shown ? " ... and " : "") + std::to_string(rest) + " more";
    add(g + " (" + label + ")");
  }
  if (s.monitor.stage != AgentStage::kMatched) add("the monitor (" + lacks(s.monitor) + ")");
  return out;
}

void StartupProgress::record(double t_s, const StartupState& s) {
  if (!all_up_s_ && agents_up(s) == s.agents.size()) all_up_s_ = t_s;
  if (!all_matched_s_ && agents_matched(s) == s.agents.size()) all_matched_s_ = t_s;
  if (!ready_s_ && ready(s)) ready_s_ = t_s;
}

std::string StartupProgress::line(double t_s, const StartupState& s, std::size_t max_ids,
                                  const char* missing) const {
  const std::string n = std::to_string(s.agents.size());
  char when[32];
  std::snprintf(when, sizeof when, " after %.1f s", t_s);
  std::string out = std::to_string(agents_up(s)) + "/" + n + " agents up, " +
                    std::to_string(agents_matched(s)) + "/" + n + " matched";
  if (ready(s)) return out + ", the monitor ready" + when;
  return out + when + "; " + missing + " " + missing_list(s, max_ids);
}

std::optional<std::string> StartupProgress::update(double t_s, const StartupState& s) {
  record(t_s, s);
  if (ready(s)) return std::nullopt;
  const double since = t_s - printed_at_s_;
  const bool due =
      !printed_ || (*printed_ != s && since >= opt_.min_interval_s) || since >= opt_.repeat_s;
  if (!due) return std::nullopt;
  printed_ = s;
  printed_at_s_ = t_s;
  return line(t_s, s, opt_.max_ids, "waiting for");
}

std::string StartupProgress::finish(double t_s, const StartupState& s) {
  record(t_s, s);
  return line(t_s, s, 0, "missing");
}

nlohmann::json StartupProgress::json() const {
  auto j = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nullptr; };
  return {
      {"all_up_s", j(all_up_s_)}, {"all_matched_s", j(all_matched_s_)}, {"ready_s", j(ready_s_)}};
}

StuckRestarts::Process& StuckRestarts::of(int id, double t_s) {
  for (auto& p : p_)
    if (p.id == id) return p;
  return p_.emplace_back(Process{id, t_s, 0});
}

std::vector<int> StuckRestarts::due(double t_s, const StartupState& s) {
  std::vector<int> out;
  auto check = [&](const AgentStartup& a, int id) {
    // A process not up yet has no clock: it starts when it is first seen up.
    if (a.stage != AgentStage::kUp) return;
    Process& p = of(id, t_s);
    if (t_s - p.since_s <= opt_.after_s || p.restarts >= opt_.max_restarts) return;
    ++p.restarts;
    p.since_s = t_s;
    out.push_back(id);
  };
  for (const auto& a : s.agents) check(a, a.id);
  check(s.monitor, 0);
  return out;
}

int StuckRestarts::restarts(int id) const {
  for (const auto& p : p_)
    if (p.id == id) return p.restarts;
  return 0;
}

int StuckRestarts::total() const {
  int n = 0;
  for (const auto& p : p_) n += p.restarts;
  return n;
}

StartupWatch::Step StartupWatch::look(double t_s, const StartupState& s) {
  Step step;
  if (ready(s)) {
    step.verdict = Verdict::kReady;
    step.line = progress_.finish(t_s, s);
  } else if (t_s > timeout_s_) {
    step.verdict = Verdict::kTimedOut;
    step.line = progress_.finish(t_s, s);
  } else {
    step.line = progress_.update(t_s, s);
    step.restart = restarts_.due(t_s, s);
  }
  return step;
}

nlohmann::json StartupWatch::json() const {
  nlohmann::json j = progress_.json();
  j["restarts"] = restarts_.total();
  return j;
}

std::vector<std::pair<std::size_t, std::size_t>> stop_batches(std::size_t n, std::size_t batch) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::size_t step = batch == 0 ? n : batch;
  for (std::size_t first = 0; first < n; first += step)
    out.emplace_back(first, std::min(n, first + step));
  return out;
}

}  // namespace continuum::launch

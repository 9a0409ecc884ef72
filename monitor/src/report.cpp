#include "continuum/monitor/report.hpp"

#include "continuum/monitor/csv_log.hpp"
#include "text.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace continuum::monitor {
namespace {

using text::fmt;
using text::pad;

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json agent_or_null(int id) {
  return id >= 0 ? nlohmann::json(id) : nlohmann::json(nullptr);
}

const char* record_status(const Evaluator& ev, Constraint c, const ConstraintRecord& r) {
  if (!ev.applicable(c)) return "not applicable";
  if (!r.evaluated()) return "not evaluated";
  return r.held() ? "held" : "violated";
}

nlohmann::json record_json(const Evaluator& ev, Constraint c, const ConstraintRecord& r) {
  nlohmann::json j;
  j["applicable"] = ev.applicable(c);
  j["status"] = record_status(ev, c, r);
  j["held"] =
      ev.applicable(c) && r.evaluated() ? nlohmann::json(r.held()) : nlohmann::json(nullptr);
  j["worst_margin_m"] = r.evaluated() ? num(r.worst_margin_m) : nlohmann::json(nullptr);
  j["worst_time_s"] = num(r.worst_time_s);
  j["worst_plan_time_s"] = num(r.worst_plan_time_s);
  j["worst_agent"] = agent_or_null(r.worst_agent);
  j["violated_time_s"] = r.violated_time_s;
  j["violated_samples"] = r.violated_samples;
  j["samples"] = r.samples;
  return j;
}

nlohmann::json stats_json(const RunningStats& s) {
  return {{"mean", num(s.mean())},
          {"std", num(s.stddev())},
          {"max", num(s.max())},
          {"samples", s.count()}};
}

}  // namespace

const char* to_string(Verdict::Status s) {
  switch (s) {
    case Verdict::Status::kHeld:
      return "held";
    case Verdict::Status::kViolated:
      return "violated";
    case Verdict::Status::kIncomplete:
      return "incomplete";
    case Verdict::Status::kBadInput:
      return "bad_input";
  }
  return "?";
}

Verdict decide(const Evaluator& ev, const Judge& j, const RunInfo& run) {
  Verdict v;
  if (run.interrupted || run.timed_out) {
    v.reason = std::string(run.interrupted ? "interrupted" : "timed out") +
               " before every agent reported mission_complete" +
               (j.held() ? "" : " (a constraint was violated before that)");
    return v;
  }
  if (!run.flight_ended) {
    v.reason = "the flight did not end";
    return v;
  }
  if (!j.held()) {
    v.status = Verdict::Status::kViolated;
    v.exit_code = 1;
    v.reason = "a constraint was violated";
    return v;
  }
  if (j.samples() == 0) {
    v.reason = "no sample was judged (no mission start received, or no sample in the plan)";
    return v;
  }
  const double end = run.land_cut_plan_time_s ? *run.land_cut_plan_time_s : ev.plan_duration_s();
  if (j.first_plan_time_s() > kCoverageTolerance_s ||
      j.last_plan_time_s() < end - kCoverageTolerance_s) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "judged samples cover plan time [%.3f, %.3f] s, not [0, %.3f] s",
                  j.first_plan_time_s(), j.last_plan_time_s(), end);
    v.reason = buf;
    return v;
  }
  if (j.max_gap_s() > kCoverageTolerance_s) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "no judged sample for %.3f s before plan time %.3f s",
                  j.max_gap_s(), j.max_gap_end_plan_time_s());
    v.reason = buf;
    return v;
  }
  v.status = Verdict::Status::kHeld;
  v.exit_code = 0;
  v.reason = "every constraint held";
  return v;
}

nlohmann::json report_json(const Evaluator& ev, const Judge& j, const RunInfo& run,
                           const Verdict& v) {
  const TeamConfig& cfg = ev.config();
  nlohmann::json o;
  o["held"] = v.status == Verdict::Status::kHeld;
  o["status"] = to_string(v.status);
  o["exit_code"] = v.exit_code;
  o["reason"] = v.reason;
  o["flight_ended"] = run.flight_ended;
  o["interrupted"] = run.interrupted;
  o["timed_out"] = run.timed_out;
  o["config"] = cfg.file;
  o["config_fingerprint"] = cfg.fingerprint;
  o["position_source"] = to_string(run.source);
  o["samples"] = j.samples();
  o["samples_seen"] = j.seen();
  o["dropped_samples"] = run.dropped_samples;
  o["sim_time_s"] = num(j.last_time_s());
  o["mission_start_time_s"] = run.mission_start_time_s ? nlohmann::json(*run.mission_start_time_s)
                                                       : nlohmann::json(nullptr);
  o["plan_duration_s"] = ev.plan_duration_s();
  o["mission_phase"] = {
      {"first_plan_time_s", num(j.first_plan_time_s())},
      {"last_plan_time_s", num(j.last_plan_time_s())},
      {"max_gap_s", j.max_gap_s()},
      {"land_cut_plan_time_s", run.land_cut_plan_time_s ? nlohmann::json(*run.land_cut_plan_time_s)
                                                        : nlohmann::json(nullptr)}};
  o["epsilon_m"] = ev.epsilon_m();
  o["delta_m"] = ev.delta_m();
  o["D_l_m"] = ev.D_l_m();
  o["lambda_min"] = num(ev.lambda_min());
  // How lambda_min was found: with delta, or (local mode) with the propagated bound.
  o["lambda_min_bound"] = ev.has_formation()
                              ? nlohmann::json(ev.local_bound() ? "local_propagated" : "delta")
                              : nlohmann::json(nullptr);
  o["delta_local_m"] =
      ev.local_bound() ? nlohmann::json(ev.delta_local_m()) : nlohmann::json(nullptr);
  o["plan_satisfies_theorem1"] =
      ev.has_formation() ? nlohmann::json(ev.plan_satisfies_theorem1()) : nlohmann::json(nullptr);
  const SingularRecord& s = j.min_singular_value();
  const bool has_sigma = std::isfinite(s.value);
  o["min_singular_value"] = {
      {"value", has_sigma ? num(s.value) : nlohmann::json(nullptr)},
      {"time_s", num(s.time_s)},
      {"plan_time_s", num(s.plan_time_s)},
      {"planned", num(ev.planned_min_singular_value())},
      {"at_least_lambda_min", has_sigma && std::isfinite(ev.lambda_min())
                                  ? nlohmann::json(s.value >= ev.lambda_min())
                                  : nlohmann::json(nullptr)}};

  nlohmann::json phases = nlohmann::json::array();
  for (std::size_t i = 0; i < ev.phases().size(); ++i) {
    nlohmann::json phase = phase_json(ev.phases()[i], i);
    phase["samples"] = j.phase_samples(i);
    phases.push_back(std::move(phase));
  }
  o["phases"] = phases;

  nlohmann::json cons;
  for (Constraint c : kConstraints) {
    nlohmann::json r = record_json(ev, c, j.total(c));
    nlohmann::json segs = nlohmann::json::array();
    for (std::size_t i = 0; i < ev.phases().size(); ++i) {
      nlohmann::json sj = record_json(ev, c, j.in_phase(c, i));
      sj["phase"] = ev.phases()[i].name();
      segs.push_back(sj);
    }
    r["segments"] = segs;
    cons[to_string(c)] = r;
  }
  o["constraints"] = cons;

  nlohmann::json agents = nlohmann::json::object();
  for (int id : ev.ids()) {
    const AgentRecord& r = j.agents().at(id);
    nlohmann::json a;
    a["role"] = ev.is_leader(id) ? "leader" : "follower";
    a["local_deviation"] = stats_json(r.local_deviation);
    a["global_deviation"] = stats_json(r.global_deviation);
    nlohmann::json worst;
    for (Constraint c : kConstraints)
      worst[to_string(c)] = ev.applicable(c) ? num(r.worst_margin_m[static_cast<std::size_t>(c)])
                                             : nlohmann::json(nullptr);
    a["worst_margin_m"] = worst;
    a["reported_global_desired_error_max_m"] = r.reported_global_error_max_m;
    const auto m = run.last_mode.find(id);
    a["last_mode"] = m != run.last_mode.end() ? nlohmann::json(continuum::to_string(m->second))
                                              : nlohmann::json(nullptr);
    const auto mc = run.mission_complete.find(id);
    a["mission_complete"] = mc != run.mission_complete.end() && mc->second;
    a["crashed"] = run.crashed.count(id) > 0;
    agents[std::to_string(id)] = a;
  }
  o["agents"] = agents;
  o["contacts"] = run.contacts ? nlohmann::json(*run.contacts) : nlohmann::json(nullptr);
  o["crashed"] = run.crashed;
  return o;
}

std::string preflight_line(const Evaluator& ev) {
  if (!ev.has_formation()) return "";
  std::string basis =
      ev.local_bound()
          ? "local mode, every agent within its propagated bound A_i delta_l, delta_local " +
                fmt(ev.delta_local_m(), "%.4f") + " m"
          : "delta " + fmt(ev.delta_m(), "%.4f") + " m";
  const char* verdict = ev.plan_satisfies_theorem1() ? "satisfied"
                        : ev.local_bound()           ? "UNSAFE IN LOCAL MODE"
                                                     : "not satisfied";
  return "Theorem 1 before the flight (" + basis + "): lambda_min " + fmt(ev.lambda_min(), "%.4f") +
         ", planned min sigma_min(Q) " + fmt(ev.planned_min_singular_value(), "%.4f") + ": " +
         verdict;
}

std::string report_text(const Evaluator& ev, const Judge& j, const RunInfo& run, const Verdict& v) {
  std::ostringstream os;
  os << "continuum-monitor: " << ev.ids().size() << " agent(s), " << j.samples()
     << " samples judged, plan time [" << fmt(j.first_plan_time_s(), "%.3f") << ", "
     << fmt(j.last_plan_time_s(), "%.3f") << "] s of " << fmt(ev.plan_duration_s(), "%.3f")
     << " s, positions from " << to_string(run.source) << "\n";
  os << "epsilon " << fmt(ev.epsilon_m(), "%.3f") << " m, delta " << fmt(ev.delta_m(), "%.3f")
     << " m, D_l " << fmt(ev.D_l_m(), "%.3f") << " m\n";
  if (ev.has_formation()) os << preflight_line(ev) << "\n";
  os << "\n";
  os << pad("constraint", 18) << pad("status", 16) << pad("worst (m)", 11) << pad("t (s)", 10)
     << pad("tau (s)", 10) << pad("agent", 7) << "violated (s)\n";
  for (Constraint c : kConstraints) {
    if (!ev.listed(c)) continue;
    const ConstraintRecord& r = j.total(c);
    os << pad(to_string(c), 18) << pad(record_status(ev, c, r), 16)
       << pad(r.evaluated() ? fmt(r.worst_margin_m) : "-", 11)
       << pad(fmt(r.worst_time_s, "%.3f"), 10) << pad(fmt(r.worst_plan_time_s, "%.3f"), 10)
       << pad(r.worst_agent >= 0 ? std::to_string(r.worst_agent) : "-", 7)
       << (ev.applicable(c) ? fmt(r.violated_time_s, "%.3f") : "-") << "\n";
  }
  if (!ev.phases().empty()) {
    os << "\nworst margin (m) per plan phase (! = violated):\n" << pad("phase", 22);
    for (Constraint c : kConstraints)
      if (ev.listed(c)) os << pad(to_string(c), 18);
    os << "\n";
    for (std::size_t i = 0; i < ev.phases().size(); ++i) {
      os << pad(ev.phases()[i].name(), 22);
      for (Constraint c : kConstraints) {
        if (!ev.listed(c)) continue;
        const ConstraintRecord& r = j.in_phase(c, i);
        std::string cell = !ev.applicable(c) ? "n/a"
                           : !r.evaluated()  ? "-"
                                             : fmt(r.worst_margin_m) + (r.held() ? "" : " !") +
                                                  " (" + std::to_string(r.worst_agent) + ")";
        os << pad(cell, 18);
      }
      os << "\n";
    }
  }
  os << "\ndeviation (m) over the mission phase:\n"
     << pad("agent", 7) << pad("role", 10) << pad("local mean/std/max", 27)
     << "global mean/std/max\n";
  for (int id : ev.ids()) {
    const AgentRecord& r = j.agents().at(id);
    auto triple = [](const RunningStats& s) {
      return fmt(s.mean(), "%.3f") + " / " + fmt(s.stddev(), "%.3f") + " / " + fmt(s.max(), "%.3f");
    };
    os << pad(std::to_string(id), 7) << pad(ev.is_leader(id) ? "leader" : "follower", 10)
       << pad(triple(r.local_deviation), 27) << triple(r.global_deviation) << "\n";
  }
  if (ev.has_formation()) {
    const SingularRecord& s = j.min_singular_value();
    os << "\nsmallest singular value of the actual Q: "
       << (std::isfinite(s.value)
               ? fmt(s.value, "%.4f") + " at tau " + fmt(s.plan_time_s, "%.3f") + " s"
               : std::string("-"))
       << " (lambda_min " << fmt(ev.lambda_min(), "%.4f") << ", planned min "
       << fmt(ev.planned_min_singular_value(), "%.4f") << ")\n";
  }
  if (run.contacts) os << "contact episodes: " << *run.contacts << "\n";
  if (!run.crashed.empty()) {
    os << "crashed:";
    for (int id : run.crashed) os << " " << id;
    os << "\n";
  }
  if (run.dropped_samples) os << "incomplete ticks dropped: " << run.dropped_samples << "\n";
  os << "\nresult: " << to_string(v.status) << " (exit " << v.exit_code << "): " << v.reason
     << "\n";
  return os.str();
}

}  // namespace continuum::monitor

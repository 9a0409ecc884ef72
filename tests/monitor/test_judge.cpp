// The Judge's bookkeeping and the verdict, on hand-made evaluations.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/monitor/judge.hpp"
#include "continuum/monitor/live_view.hpp"
#include "continuum/monitor/report.hpp"
#include "fixture.hpp"

namespace cm = continuum::monitor;
using cm::Constraint;

namespace {

// An evaluation of the fixture team in which every margin is `base`, except
// agent `who`'s margin of constraint `c`, which is `m`.
cm::Evaluation eval(const cm::Evaluator& ev, double t, bool judged = true, double base = 0.2,
                    int who = -1, Constraint c = Constraint::kCollision, double m = 0.0) {
  return cm::testing::evaluation(
      ev, t, [&](int id, Constraint k) { return id == who && k == c ? m : base; }, judged,
      0.4 - base);
}

}  // namespace

TEST(RunningStats, MeanPopulationStdAndMax) {
  cm::RunningStats s;
  EXPECT_TRUE(std::isnan(s.mean()));
  for (double x : {1.0, 2.0, 3.0, 4.0}) s.add(x);
  EXPECT_EQ(s.count(), 4u);
  EXPECT_DOUBLE_EQ(s.mean(), 2.5);
  EXPECT_NEAR(s.stddev(), std::sqrt(1.25), 1e-12);
  EXPECT_DOUBLE_EQ(s.max(), 4.0);
}

TEST(Judge, AllHeldKeepsTheWorstMarginAndItsFirstOccurrence) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  j.add(eval(ev, 0.0, true, 0.3));
  j.add(eval(ev, 0.5, true, 0.3, 2, Constraint::kCollision, 0.05));
  j.add(eval(ev, 1.0, true, 0.3, 3, Constraint::kCollision, 0.05));  // tie: the first stays
  EXPECT_TRUE(j.held());
  const auto& r = j.total(Constraint::kCollision);
  EXPECT_TRUE(r.held());
  EXPECT_EQ(r.samples, 3u);
  EXPECT_DOUBLE_EQ(r.worst_margin_m, 0.05);
  EXPECT_EQ(r.worst_agent, 2);
  EXPECT_DOUBLE_EQ(r.worst_plan_time_s, 0.5);
  EXPECT_DOUBLE_EQ(r.worst_time_s, 100.5);
  EXPECT_DOUBLE_EQ(r.violated_time_s, 0.0);
  EXPECT_DOUBLE_EQ(j.total(Constraint::kLocalDeviation).worst_margin_m, 0.3);
}

TEST(Judge, ViolatedTimeIsTheTrapezoidOverJudgedSamples) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  // Violated at tau = 1.0 and 1.5 of samples every 0.5 s from 0.5 to 2.5:
  // half of [0.5, 1.0] + all of [1.0, 1.5] + half of [1.5, 2.0] = 1.0 s.
  for (double t : {0.5, 1.0, 1.5, 2.0, 2.5}) {
    const bool bad = t == 1.0 || t == 1.5;
    j.add(eval(ev, t, true, 0.2, 4, Constraint::kGlobalDeviation, bad ? -0.1 * t : 0.1));
  }
  const auto& r = j.total(Constraint::kGlobalDeviation);
  EXPECT_FALSE(r.held());
  EXPECT_FALSE(j.held());
  EXPECT_EQ(r.violated_samples, 2u);
  EXPECT_NEAR(r.violated_time_s, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.worst_margin_m, -0.15);
  EXPECT_EQ(r.worst_agent, 4);
  // Phase 0 = segment 1 [0, 2), phase 1 = hold 1 [2, 3]: everything violated
  // lies in phase 0; the half gap [1.5, 2.0] belongs to the 1.5 sample.
  EXPECT_NEAR(j.in_phase(Constraint::kGlobalDeviation, 0).violated_time_s, 1.0, 1e-12);
  EXPECT_FALSE(j.in_phase(Constraint::kGlobalDeviation, 0).held());
  EXPECT_TRUE(j.in_phase(Constraint::kGlobalDeviation, 1).held());
  EXPECT_EQ(j.in_phase(Constraint::kGlobalDeviation, 1).samples, 2u);
  EXPECT_DOUBLE_EQ(j.in_phase(Constraint::kGlobalDeviation, 1).worst_margin_m, 0.1);
  EXPECT_EQ(j.phase_samples(0), 3u);
  // Others untouched.
  EXPECT_TRUE(j.total(Constraint::kContainment).held());
}

TEST(Judge, AViolationAcrossAPhaseBoundarySplitsItsTime) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  j.add(eval(ev, 1.8, true, -0.05));  // every margin violated
  j.add(eval(ev, 2.2, true, -0.05));
  const auto& total = j.total(Constraint::kContainment);
  EXPECT_NEAR(total.violated_time_s, 0.4, 1e-12);
  EXPECT_NEAR(j.in_phase(Constraint::kContainment, 0).violated_time_s, 0.2, 1e-12);
  EXPECT_NEAR(j.in_phase(Constraint::kContainment, 1).violated_time_s, 0.2, 1e-12);
}

TEST(Judge, SamplesOutsideThePhaseAreSeenButNotJudged) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  j.add(eval(ev, -1.0, false, -5.0));  // on the ground, far off: not judged
  j.add(eval(ev, 0.0, true, -0.1));
  j.add(eval(ev, 0.5, false, -0.1));  // a sample cut from the phase breaks the integral
  j.add(eval(ev, 1.0, true, -0.1));
  EXPECT_EQ(j.seen(), 4u);
  EXPECT_EQ(j.samples(), 2u);
  EXPECT_DOUBLE_EQ(j.total(Constraint::kCollision).worst_margin_m, -0.1);
  EXPECT_DOUBLE_EQ(j.total(Constraint::kCollision).violated_time_s, 0.0);
  EXPECT_DOUBLE_EQ(j.first_plan_time_s(), 0.0);
  EXPECT_DOUBLE_EQ(j.last_plan_time_s(), 1.0);
  EXPECT_DOUBLE_EQ(j.max_gap_s(), 1.0);
  EXPECT_DOUBLE_EQ(j.last_time_s(), 101.0);
}

TEST(Judge, PerAgentDeviationStatisticsAndWorstMargins) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  // Deviation = 0.4 - base: 0.1, 0.2, 0.3.
  j.add(eval(ev, 0.0, true, 0.3));
  j.add(eval(ev, 0.1, true, 0.2));
  j.add(eval(ev, 0.2, true, 0.1, 1, Constraint::kContainment, -0.3));
  const auto& a = j.agents().at(1);
  EXPECT_NEAR(a.local_deviation.mean(), 0.2, 1e-12);
  EXPECT_NEAR(a.local_deviation.stddev(), std::sqrt(2.0 / 300.0), 1e-12);
  EXPECT_NEAR(a.global_deviation.max(), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(a.worst_margin_m[static_cast<std::size_t>(Constraint::kContainment)], -0.3);
  EXPECT_DOUBLE_EQ(
      j.agents().at(2).worst_margin_m[static_cast<std::size_t>(Constraint::kContainment)], 0.1);
}

TEST(Judge, SmallestActualSingularValueAndItsTime) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  auto e = eval(ev, 0.0);
  j.add(e);
  e = eval(ev, 0.7);
  e.min_singular_value = 0.8;
  j.add(e);
  e = eval(ev, 0.9);
  e.min_singular_value = 0.9;
  j.add(e);
  EXPECT_DOUBLE_EQ(j.min_singular_value().value, 0.8);
  EXPECT_DOUBLE_EQ(j.min_singular_value().plan_time_s, 0.7);
}

TEST(Judge, SingleVehicleIgnoresInapplicableConstraints) {
  const cm::Evaluator ev(cm::testing::team_config(cm::testing::kSingleYaml));
  cm::Judge j(ev);
  cm::Evaluation e;
  e.plan_time_s = 0.5;
  e.phase = ev.phase_index(0.5);
  e.judged = true;
  cm::AgentResult a;
  a.id = 7;
  a.leader = true;
  a.local_deviation_m = a.global_deviation_m = 0.1;
  a.local_margin_m = a.global_margin_m = 0.3;
  e.agents.push_back(a);
  j.add(e);
  EXPECT_TRUE(j.held());
  EXPECT_FALSE(j.total(Constraint::kContainment).evaluated());
  EXPECT_EQ(j.total(Constraint::kGlobalDeviation).samples, 1u);
}

TEST(Verdict, DecidesFromTheRecordAndHowTheRunEnded) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge good(ev);
  for (double t = 0.0; t <= 3.0 + 1e-9; t += 0.05) good.add(eval(ev, t));
  cm::RunInfo run;
  run.flight_ended = true;
  auto v = cm::decide(ev, good, run);
  EXPECT_EQ(v.status, cm::Verdict::Status::kHeld);
  EXPECT_EQ(v.exit_code, 0);

  cm::RunInfo stopped = run;
  stopped.interrupted = true;
  EXPECT_EQ(cm::decide(ev, good, stopped).exit_code, 3);
  cm::RunInfo timed = run;
  timed.timed_out = true;
  EXPECT_EQ(cm::decide(ev, good, timed).exit_code, 3);
  cm::RunInfo unfinished;
  EXPECT_EQ(cm::decide(ev, good, unfinished).exit_code, 3);

  cm::Judge bad(ev);
  for (double t = 0.0; t <= 3.0 + 1e-9; t += 0.05)
    bad.add(
        eval(ev, t, true, 0.2, 4, Constraint::kLocalDeviation, t > 1.0 && t < 1.2 ? -0.01 : 0.1));
  v = cm::decide(ev, bad, run);
  EXPECT_EQ(v.status, cm::Verdict::Status::kViolated);
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_EQ(cm::decide(ev, bad, stopped).exit_code, 3);  // interrupted: incomplete even so

  cm::Judge partial(ev);
  for (double t = 0.0; t <= 2.0; t += 0.05) partial.add(eval(ev, t));
  v = cm::decide(ev, partial, run);
  EXPECT_EQ(v.exit_code, 3);
  EXPECT_NE(v.reason.find("cover"), std::string::npos);
  cm::RunInfo landed = run;
  landed.land_cut_plan_time_s = 2.0;  // an ordered landing ended the phase there
  EXPECT_EQ(cm::decide(ev, partial, landed).exit_code, 0);

  cm::Judge none(ev);
  EXPECT_EQ(cm::decide(ev, none, run).exit_code, 3);

  cm::Judge gap(ev);  // covers both ends, but nothing in (1.0, 1.5)
  for (int k = 0; k <= 60; ++k)
    if (k < 20 || k >= 30) gap.add(eval(ev, 0.05 * k));
  v = cm::decide(ev, gap, run);
  EXPECT_EQ(v.exit_code, 3);
  EXPECT_NEAR(gap.max_gap_s(), 0.55, 1e-9);
  EXPECT_NEAR(gap.max_gap_end_plan_time_s(), 1.5, 1e-9);
  EXPECT_NE(v.reason.find("no judged sample"), std::string::npos);
}

TEST(Report, JsonCarriesTheDocumentedKeys) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  for (double t = 0.0; t <= 3.0 + 1e-9; t += 0.05)
    j.add(eval(ev, t, true, 0.2, 4, Constraint::kContainment, t > 2.5 ? -0.02 : 0.2));
  cm::RunInfo run;
  run.flight_ended = true;
  run.source = cm::PositionSource::kTruth;
  const auto v = cm::decide(ev, j, run);
  const auto o = cm::report_json(ev, j, run, v);
  EXPECT_EQ(o["held"], false);
  EXPECT_EQ(o["status"], "violated");
  EXPECT_EQ(o["exit_code"], 1);
  EXPECT_EQ(o["samples"], j.samples());
  EXPECT_EQ(o["position_source"], "ground_truth");
  EXPECT_DOUBLE_EQ(o["lambda_min"].get<double>(), ev.lambda_min());
  EXPECT_DOUBLE_EQ(o["min_singular_value"]["value"].get<double>(), 1.0);
  EXPECT_EQ(o["min_singular_value"]["at_least_lambda_min"], true);
  const auto& c = o["constraints"]["containment"];
  EXPECT_EQ(c["held"], false);
  EXPECT_EQ(c["status"], "violated");
  EXPECT_DOUBLE_EQ(c["worst_margin_m"].get<double>(), -0.02);
  EXPECT_EQ(c["worst_agent"], 4);
  EXPECT_GT(c["violated_time_s"].get<double>(), 0.0);
  ASSERT_EQ(c["segments"].size(), 2u);
  EXPECT_EQ(c["segments"][0]["phase"], "segment 1 (0->1)");
  EXPECT_EQ(c["segments"][0]["held"], true);
  EXPECT_EQ(c["segments"][1]["held"], false);
  EXPECT_EQ(o["constraints"]["collision"]["held"], true);
  for (const char* name : {"local_deviation", "global_deviation"})
    for (const char* stat : {"mean", "std", "max"})
      EXPECT_TRUE(o["agents"]["4"][name][stat].is_number()) << name << "." << stat;
  EXPECT_NEAR(o["agents"]["4"]["local_deviation"]["mean"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(o["agents"]["1"]["role"], "leader");
  EXPECT_EQ(o["phases"].size(), 2u);
  EXPECT_NE(cm::report_text(ev, j, run, v).find("violated (exit 1)"), std::string::npos);
}

TEST(Report, SingleVehicleConstraintsAreNotApplicable) {
  const cm::Evaluator ev(cm::testing::team_config(cm::testing::kSingleYaml));
  cm::Judge j(ev);
  const auto o = cm::report_json(ev, j, {}, cm::decide(ev, j, {}));
  EXPECT_EQ(o["constraints"]["containment"]["status"], "not applicable");
  EXPECT_TRUE(o["constraints"]["containment"]["held"].is_null());
  EXPECT_EQ(o["constraints"]["collision"]["applicable"], false);
  EXPECT_EQ(o["constraints"]["local_deviation"]["status"], "not evaluated");
}

TEST(LiveTable, FixedLineCountColourOnlyWhenAskedAndViolationsNamed) {
  const cm::Evaluator ev(cm::testing::team_config());
  cm::Judge j(ev);
  const auto e = eval(ev, 1.0, true, 0.2, 3, Constraint::kCollision, -0.05);
  j.add(e);
  std::map<int, cm::LiveAgent> agents;
  for (int id : ev.ids()) agents[id] = {continuum::FlightMode::kMission, 400, false, true};
  // Room for the table as it always was: a header, the column header, an
  // agent per line, the totals.
  const cm::LiveLayout room{200, 50};
  const std::size_t height = ev.ids().size() + 3;
  const auto table = [&](const cm::Evaluation* latest, const std::map<int, cm::LiveAgent>& a,
                         const cm::Judge& judge, bool colour) {
    std::string s;
    for (const auto& l :
         cm::live_view(ev, latest, a, judge, cm::PositionSource::kTruth, colour, room))
      s += l + "\n";
    return s;
  };
  const std::string plain = table(&e, agents, j, false);
  const std::string colour = table(&e, agents, j, true);
  const auto lines = [](const std::string& s) {
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  };
  EXPECT_EQ(lines(plain), height);
  EXPECT_EQ(lines(colour), height);
  EXPECT_EQ(plain.find('\x1b'), std::string::npos);
  EXPECT_NE(colour.find("\x1b[31m"), std::string::npos);
  EXPECT_NE(plain.find("-0.050  VIOLATED"), std::string::npos);
  EXPECT_NE(plain.find("mission"), std::string::npos);
  EXPECT_NE(plain.find("segment 1 (0->1)"), std::string::npos);
  // Outside the mission phase the margins show, but nothing is judged.
  auto idle = eval(ev, -1.0, false, -0.3);
  const std::string off = table(&idle, agents, j, false);
  EXPECT_EQ(off.find("VIOLATED  "), std::string::npos);
  EXPECT_NE(off.find("-0.300"), std::string::npos);
  EXPECT_NE(off.find("[not judged]"), std::string::npos);
  // A follower in fallback, a leader whose state DEADLINE passed: both named
  // on their lines, and the table keeps its height.
  EXPECT_EQ(plain.find("fallback"), std::string::npos);
  EXPECT_EQ(plain.find("silent"), std::string::npos);
  agents[4].fallback = true;
  agents[1].silent = true;
  const std::string flagged = table(&e, agents, j, false);
  EXPECT_EQ(lines(flagged), height);
  const auto line_of = [&](const std::string& who) {
    const auto at = flagged.find("\n" + who);
    return flagged.substr(at + 1, flagged.find('\n', at + 1) - at - 1);
  };
  EXPECT_NE(line_of("4 F").find("400 fallback"), std::string::npos) << flagged;
  EXPECT_NE(line_of("1 L").find("400 silent"), std::string::npos) << flagged;
  // No sample yet: still the same shape.
  EXPECT_EQ(lines(table(nullptr, {}, cm::Judge(ev), false)), height);
}

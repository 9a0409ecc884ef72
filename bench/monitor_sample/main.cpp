// Cost of one monitor sample for the paper's team (config/five_agent.yaml):
// Evaluator::evaluate (containment, collision, local and global deviation,
// sigma_min of the actual Q) plus Judge::add, over the mission phase, with
// every agent a few centimetres off its plan position.
//   bench_monitor_sample --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "continuum/config.hpp"
#include "continuum/monitor/evaluator.hpp"
#include "continuum/monitor/judge.hpp"

namespace {

void BM_MonitorSample(benchmark::State& state) {
  using namespace continuum;
  const TeamConfig cfg =
      load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml");
  const monitor::Evaluator ev(cfg);
  monitor::Judge judge(ev);
  const double T = ev.plan_duration_s();
  const double rate_hz = cfg.sim.mocap.rate_hz;  // the monitor judges at the state rate
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double tau = std::fmod(static_cast<double>(k) / rate_hz, T);
    monitor::Sample s;
    s.tick = k;
    s.time_s = tau;
    for (int id : ev.ids()) {
      monitor::AgentInput a;
      a.mode = FlightMode::kMission;
      const Vec3 plan = ev.global_desired(id, tau);
      a.position_m = plan + Vec3(0.03 * std::sin(tau + id), 0.02 * std::cos(tau), 0.0);
      a.truth_m = a.position_m;
      a.estimate_m = a.position_m;
      a.local_desired_m = plan;
      a.reported_global_m = plan;
      s.agents[id] = a;
    }
    const monitor::Evaluation e = ev.evaluate(s, tau);
    judge.add(e);
    benchmark::DoNotOptimize(e.min_singular_value);
    ++k;
  }
  state.counters["agents"] = static_cast<double>(ev.ids().size());
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonitorSample)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

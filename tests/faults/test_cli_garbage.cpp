// Every program that reads a file is fed truncated and random files: each
// must exit 2 with a message on stderr, never die of a signal, never hang,
// and never start anything (no DDS participant is created for a bad config).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../e2e/run.hpp"
#include "continuum/config.hpp"

namespace fs = std::filesystem;
using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class CliGarbage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("continuum_garbage_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // Truncations of every shipped config at spread-out byte offsets, then
    // random bytes and random printable text (seeded: the same files every run).
    int n = 0;
    for (const char* cfg : {"config/five_agent.yaml", "config/single_square.yaml",
                            "config/five_agent_local_wind.yaml"}) {
      const std::string text = slurp(source(cfg));
      for (double frac : {0.0, 0.03, 0.1, 0.25, 0.4, 0.55, 0.7, 0.85, 0.97}) {
        const auto len = static_cast<std::size_t>(frac * static_cast<double>(text.size()));
        add("trunc" + std::to_string(n++) + ".yaml", text.substr(0, len));
      }
    }
    std::mt19937_64 rng(20260515);
    for (int i = 0; i < 6; ++i) {
      std::string bytes(64 + rng() % 2048, '\0');
      for (auto& c : bytes) c = static_cast<char>(rng() & 0xff);
      add("random" + std::to_string(i) + ".bin", bytes);
    }
    const std::string printable = "abcxyz:-[]{}, \n\t0123456789.#&*!|>'\"%@`";
    for (int i = 0; i < 6; ++i) {
      std::string text(64 + rng() % 2048, ' ');
      for (auto& c : text) c = printable[rng() % printable.size()];
      add("text" + std::to_string(i) + ".yaml", text);
    }
    add("nul.yaml", std::string("team:\0\0\0", 8));
  }
  void TearDown() override { fs::remove_all(dir_); }

  void add(const std::string& name, const std::string& content) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    // A truncation that still loads is a valid config, not garbage: leave it out
    // (it would start a real flight). The loader decides, as the programs do.
    try {
      (void)continuum::load_team_config(p.string());
      fs::remove(p);
      return;
    } catch (const continuum::yaml::ConfigError&) {
    }
    files_.push_back(p.string());
  }

  void expect_exit_2(const std::vector<std::string>& argv, const std::string& file) {
    const auto r = run(argv, 20.0);
    EXPECT_EQ(r.status, 2) << argv[0] << " on " << file << " (status >= 128 is a signal)\n"
                           << r.err;
    EXPECT_FALSE(r.err.empty()) << argv[0] << " on " << file << ": no message";
  }

  fs::path dir_;
  std::vector<std::string> files_;
};

TEST_F(CliGarbage, EveryConfigReaderExitsTwoWithAMessage) {
  ASSERT_GE(files_.size(), 30u);
  for (const auto& f : files_) {
    expect_exit_2({bin("continuum-plan"), "check", f}, f);
    expect_exit_2({bin("continuum-plan"), "check", f, "--json"}, f);
    expect_exit_2({bin("continuum-sim"), "--config", f}, f);
    expect_exit_2({bin("continuum-agent"), "--id", "1", "--config", f}, f);
    expect_exit_2({bin("continuum-monitor"), "--config", f, "--no-live"}, f);
    expect_exit_2({bin("continuum-launch"), f, "--json"}, f);
  }
}

TEST_F(CliGarbage, GarbageOverridesExitTwo) {
  const std::string cfg = source("config/five_agent.yaml");
  for (const char* set : {"team.delta=[", "team.delta=.nan", "agents.99.id=1", "=", "team..x=1",
                          "faults.sample_max_age=-1", "plan.waypoints.0={", "team.delta=1e999"}) {
    expect_exit_2({bin("continuum-plan"), "check", cfg, "--set", set}, set);
    expect_exit_2({bin("continuum-sim"), "--config", cfg, "--set", set}, set);
    expect_exit_2({bin("continuum-agent"), "--id", "1", "--config", cfg, "--set", set}, set);
    expect_exit_2({bin("continuum-monitor"), "--config", cfg, "--set", set}, set);
    expect_exit_2({bin("continuum-launch"), cfg, "--set", set}, set);
  }
}

TEST_F(CliGarbage, PlotExitsTwoOnGarbageLogs) {
  const std::string header =
      "t_s,tick,tau_s,agent,role,mode,x_m,y_m,z_m\n1.0,400,0.1,1,leader,mission,0.5,";
  std::vector<std::string> logs = files_;
  const fs::path h = dir_ / "header_only.csv";
  std::ofstream(h) << header;
  logs.push_back(h.string());
  for (const auto& f : logs)
    expect_exit_2({bin("continuum-plot"), f, "-o", (dir_ / "figs").string()}, f);
  EXPECT_FALSE(fs::exists(dir_ / "figs" / "constraints.png"));
}

}  // namespace

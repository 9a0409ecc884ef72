// The recorded lockstep figures of the paper's configs (tests/e2e/recorded):
// a change not meant to change a flight leaves them as they are.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run.hpp"

namespace continuum::test {

// The figures tests/e2e/recorded/<config>.json holds (the same set as
// ../shared/baseline/compare.py): the verdict, sigma_min, the end time, each
// constraint's verdict and worst margin, each agent's deviation statistics.
inline nlohmann::json recorded_figures(const nlohmann::json& j) {
  const nlohmann::json& m = j.at("monitor");
  nlohmann::json out = {{"held", m.at("held")},
                        {"min_singular_value", m.value("min_singular_value", nlohmann::json())},
                        {"sim_time_s", j.at("sim_time_s")}};
  const nlohmann::json constraints = m.value("constraints", nlohmann::json::object());
  const nlohmann::json agents = j.value("agents", nlohmann::json::object());
  for (const auto& [name, c] : constraints.items())
    out["constraint." + name] = {c.at("held"), c.at("worst_margin_m")};
  for (const auto& [a, v] : agents.items())
    for (const char* k : {"local_deviation", "global_deviation"}) {
      const nlohmann::json& d = v.at(k);
      out["agent." + a + "." + k] = {d.at("mean"), d.at("std"), d.at("max"), d.at("samples")};
    }
  return out;
}

inline bool close_figure(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!close_figure(a[i], b[i])) return false;
    return true;
  }
  if (a.is_number_float() && b.is_number())
    return std::abs(a.get<double>() - b.get<double>()) <=
           1e-6 * std::max(1.0, std::abs(b.get<double>()));
  return a == b;
}

// A change not meant to change a flight leaves the motors interface's lockstep
// figures of the paper's configs as recorded.
inline void expect_as_recorded(const nlohmann::json& run, const std::string& config) {
  const std::string file = source("tests/e2e/recorded/" + config + ".json");
  std::ifstream in(file);
  ASSERT_TRUE(in) << file;
  const nlohmann::json recorded = nlohmann::json::parse(in);
  const nlohmann::json now = recorded_figures(run);
  for (const auto& [k, v] : recorded.items())
    EXPECT_TRUE(now.contains(k) && close_figure(now[k], v))
        << config << ": " << k << " now " << (now.contains(k) ? now[k].dump() : "absent")
        << ", recorded " << v.dump();
}

}  // namespace continuum::test

// continuum-plan: answers, before anything flies, whether a team configuration
// satisfies Theorem 1 of Romano et al. over its whole plan, and designs plans
// that do (the mathematics is core's designer; this file only wires the CLI).
//   continuum-plan check CONFIG [--json] [--set key.path=value ...]
//   continuum-plan design MISSION -o TEAM.yaml [--json] [--max-margin] [--set ...]
// Exit status: 0 safe / designed (or Theorem 1 not applicable), 1 Theorem 1
// violated / no safe plan exists, 2 invalid input (file or command line),
// 3 internal error.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/designer.hpp"
#include "continuum/mission.hpp"
#include "plan_check.hpp"

using namespace continuum::plan;
using continuum::TeamConfig;

int main(int argc, char** argv) {
  CLI::App app{
      "Checks continuum-deformation team configurations against Theorem 1, and designs "
      "plans that satisfy it."};
  app.require_subcommand(1);
  std::string file, output;
  bool json = false, max_margin = false;
  std::vector<std::string> overrides;
  CLI::App* check = app.add_subcommand(
      "check",
      "Validate CONFIG and check Theorem 1 over its plan (exit 0 safe, 1 violated, 2 invalid)");
  check->add_option("config", file, "team configuration (YAML)")->required();
  check->add_flag("--json", json, "print one JSON object instead of text");
  check->add_option("--set", overrides, "override a value: key.path=value (repeatable)")
      ->take_all()
      ->expected(1);
  CLI::App* design = app.add_subcommand(
      "design",
      "Design a safe plan for MISSION and write the team configuration (exit 0 designed, 1 no "
      "safe plan exists, 2 invalid)");
  design->add_option("mission", file, "mission file (YAML, docs/config.md)")->required();
  design->add_option("-o,--output", output, "team configuration to write")->required();
  design->add_flag("--json", json, "print one JSON object instead of text");
  design->add_flag("--max-margin", max_margin,
                   "maximise the margins within mission.max_duration instead of minimising time");
  design->add_option("--set", overrides, "override a mission value: key.path=value (repeatable)")
      ->take_all()
      ->expected(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitSafe : kExitInvalid;
  }

  try {
    if (design->parsed()) {
      continuum::MissionFile mf = continuum::load_mission(file, overrides);
      if (max_margin) {
        if (!mf.mission.max_duration_s) {
          std::cerr << "continuum-plan: --max-margin needs mission.max_duration (s)\n";
          return kExitInvalid;
        }
        mf.mission.objective = continuum::DesignObjective::kMaxMargin;
      }
      continuum::Design d;
      try {
        d = continuum::design_plan(mf.mission);
      } catch (const std::invalid_argument& e) {
        std::cerr << "continuum-plan: " << file << ": " << e.what() << "\n";
        return kExitInvalid;
      }
      if (d.feasible) {
        std::ofstream out(output);
        out << continuum::designed_config_yaml(mf, d, design_header(file, d, output));
        if (!out) {
          std::cerr << "continuum-plan: cannot write " << output << "\n";
          return kExitInvalid;
        }
      }
      if (json)
        std::cout << design_json(mf, d, output).dump(2) << "\n";
      else
        print_design(mf, d, std::cout);
      if (!d.feasible) {
        std::cerr << "continuum-plan: no safe plan: " << continuum::to_string(d.refused_by) << ": "
                  << d.reason << "\n";
        return kExitViolated;
      }
      return kExitSafe;
    }
    const TeamConfig cfg = continuum::load_team_config(file, overrides);
    const Report r = analyse(cfg);
    if (json)
      std::cout << to_json(r).dump(2) << "\n";
    else
      print_text(r, std::cout);
    return r.satisfied ? kExitSafe : kExitViolated;
  } catch (const continuum::yaml::ConfigError& e) {
    std::cerr << "continuum-plan: " << e.what() << "\n";
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::cerr << "continuum-plan: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

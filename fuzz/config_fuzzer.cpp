// libFuzzer target: the config loader must turn any input into a TeamConfig
// or a yaml::ConfigError, the one exception every tool maps to exit 2. Any
// other exception, a crash or a sanitizer report is a finding.
//
// Two uses of each input: as a whole config file, and its first line as a
// `--set` override applied to the paper's config (the override parser and
// the validation of overridden values see the same bytes).
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "continuum/config.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string& five_agent() {
  static const std::string text = read_file(CONTINUUM_SOURCE_DIR "/config/five_agent.yaml");
  return text;
}

void load(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    const continuum::TeamConfig cfg =
        continuum::parse_team_config(continuum::yaml::load_string(text, "fuzz.yaml", overrides));
    // Tools look agents up by id and print the canonical form.
    for (const auto& a : cfg.agents) (void)cfg.agent(a.id);
    (void)cfg.leader_ids();
  } catch (const continuum::yaml::ConfigError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  load(text, {});
  const std::string first_line = text.substr(0, text.find('\n'));
  if (!first_line.empty()) load(five_agent(), {first_line});
  return 0;
}

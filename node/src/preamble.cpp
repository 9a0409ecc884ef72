#include "continuum/node/preamble.hpp"

#include <cstdio>

#include "continuum/dds/profile.hpp"
#include "continuum/dds/security.hpp"

namespace continuum::node {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--config", o.config, "team configuration (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides, "override a config value: key.path=value (repeatable)");
  app.add_option("--domain", o.domain, "DDS domain id (0..232)")->check(CLI::Range(0, 232));
  app.add_option("--dds-profile", o.dds_profile,
                 "Fast DDS XML profile (default: $FASTRTPS_DEFAULT_PROFILES_FILE; docs/deploy.md)");
  app.add_option("--security", o.security, dds::kSecurityHelp);
}

Started start(CLI::App& app, int argc, char** argv, const char* program, const CommonOptions& o,
              const IdentityOf& identity, const ConfigCheck& check) {
  auto bad = [program](const std::string& what) {
    std::fprintf(stderr, "%s: %s\n", program, what.c_str());
    return Started{std::nullopt, 2};
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return Started{std::nullopt, app.exit(e) == 0 ? 0 : 2};
  }
  if (!o.dds_profile.empty())
    if (const std::string err = dds::use_profile_file(o.dds_profile); !err.empty()) return bad(err);
  Started s;
  try {
    s.config = load_team_config(o.config, o.overrides);
  } catch (const yaml::ConfigError& e) {
    return bad(e.what());
  }
  if (check)
    if (const std::string err = check(*s.config); !err.empty()) return bad(err);
  // The team's permissions grant no PX4 topic, and PX4's Micro XRCE-DDS Agent
  // would need an identity of its own (docs/px4.md).
  if (!o.security.empty() && s.config->vehicle.interface == VehicleInterface::kPx4)
    return bad("--security: vehicle.interface px4 is not secured (docs/px4.md)");
  if (!o.security.empty())
    if (const std::string err = dds::check_identity_dir(o.security, o.domain, identity(*s.config));
        !err.empty())
      return bad("DDS Security: " + err);
  return s;
}

}  // namespace continuum::node

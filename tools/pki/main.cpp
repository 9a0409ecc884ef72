// continuum-pki: creates a team's PKI for DDS Security (docs/security.md).
#include <CLI/CLI.hpp>
#include <iostream>

#include "continuum/config.hpp"
#include "pki.hpp"

int main(int argc, char** argv) {
  CLI::App app(
      "continuum-pki: creates the DDS Security PKI of the team in CONFIG: an identity CA and a "
      "permissions CA (CA keys in DIR/ca), one identity per process (DIR/agent<ID>, DIR/sim, "
      "DIR/monitor, DIR/operator: certificate, key, signed permissions with least privilege, "
      "the signed governance and both CA certificates), DIR mode 0700 and keys 0600. Give a "
      "process its identity with --security DIR/<identity> (continuum-launch --secure --pki "
      "DIR does). Exit 0 made, 2 bad input. See docs/security.md.",
      "continuum-pki");
  std::string config, dir;
  std::vector<std::string> sets;
  bool single_ca = false, json = false;
  app.add_option("CONFIG", config, "team configuration (YAML, docs/config.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out,-o", dir, "directory to create (must not exist, or be empty)")->required();
  app.add_option("--set", sets, "override a config value, key.path=value (repeatable)")
      ->allow_extra_args(false);
  app.add_flag("--single-ca", single_ca,
               "one CA signs the identities and the governance and permissions");
  app.add_flag("--json", json, "list what was made as one JSON object on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  continuum::TeamConfig cfg;
  try {
    cfg = continuum::load_team_config(config, sets);
  } catch (const continuum::yaml::ConfigError& e) {
    std::cerr << "continuum-pki: " << e.what() << "\n";
    return 2;
  }
  try {
    const continuum::pki::Pki p = continuum::pki::create_pki(cfg, {dir, single_ca, {}});
    if (json) {
      std::cout << continuum::pki::pki_json(p) << "\n";
    } else {
      std::cout << "continuum-pki: " << p.dir << ": " << p.identities.size() << " identities (";
      for (std::size_t i = 0; i < p.identities.size(); ++i)
        std::cout << (i ? ", " : "") << p.identities[i].name;
      std::cout << "), " << (single_ca ? "one CA" : "identity CA and permissions CA") << ", "
                << continuum::to_string(cfg.security.protection) << ", domains "
                << cfg.security.domain_min << ".." << cfg.security.domain_max << "\n";
    }
  } catch (const continuum::pki::PkiError& e) {
    std::cerr << "continuum-pki: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

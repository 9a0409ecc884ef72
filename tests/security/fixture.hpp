// A team PKI in a private temp dir, made by the code continuum-pki runs.
#pragma once

#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "continuum/config.hpp"
#include "pki.hpp"
#include "process.hpp"

namespace continuum::security_test {

inline std::string src(const std::string& p) { return std::string(CONTINUUM_SOURCE_DIR) + "/" + p; }
inline std::string bin(const std::string& p) { return std::string(CONTINUUM_BIN_DIR) + "/" + p; }

/// The paper's team (or `config` with `sets`) and a PKI of it in a temp dir.
struct TeamPki {
  explicit TeamPki(const std::string& config = "config/five_agent.yaml",
                   const std::vector<std::string>& sets = {}, pki::PkiOptions opt = {})
      : cfg(load_team_config(src(config), sets)) {
    opt.dir = tmp.path() + "/pki";
    made = pki::create_pki(cfg, opt);
  }
  std::string identity(const std::string& name) const { return made.dir + "/" + name; }
  std::string file(const std::string& name, const char* f) const {
    return identity(name) + "/" + f;
  }

  launch::TempDir tmp{"continuum-pki-test"};
  TeamConfig cfg;
  pki::Pki made;
};

inline unsigned mode_of(const std::string& path) {
  struct stat st {};
  ::stat(path.c_str(), &st);
  return st.st_mode & 0777;
}

}  // namespace continuum::security_test

// What continuum-launch checks and prepares before it starts any process:
// the PKI, the programs, the DDS profile, the identities, the deployment
// (--netns, --discovery-server), the domain lock. Each step either passes or
// refuses with a message and an exit status, and nothing has been started
// when one refuses (docs/launch.md, "What happens, in order", step 1).
#pragma once

#include <optional>
#include <string>

#include "continuum/config.hpp"
#include "launcher.hpp"
#include "process.hpp"

namespace continuum::launch {

/// Why the launcher stops before starting anything.
struct Refusal {
  std::string message;  ///< printed after "continuum-launch: "
  int exit_status = kExitBadInput;
};
using Check = std::optional<Refusal>;

/// --secure or security.enabled: sets opt.secure and opt.pki (absolute): --pki,
/// else security.pki, else a PKI made for the run in `run_pki` (with
/// --emit-compose FILE: FILE.pki, kept for the containers, made if missing).
Check secure_options(Options& opt, const TeamConfig& cfg, std::optional<TempDir>& run_pki);
/// --emit-compose FILE: writes the team's compose file and says so.
Check emit_compose(const Options& opt, const TeamConfig& cfg);
/// continuum-sim, -agent and -monitor are executable in bin_dir.
Check check_programs(const std::string& bin_dir);

/// --foxglove: the address parses and nothing listens on it yet (the monitor
/// binds it later; checked here so that a port in use stops the launch before
/// any process starts).
Check check_foxglove(const Options& opt);
/// The DDS profile (--dds-profile or the default) is a readable file: its
/// absolute path into `profile` and FASTRTPS_DEFAULT_PROFILES_FILE (our own
/// participant reads it too).
Check use_dds_profile(const Options& opt, std::string& profile);
/// Secured: every identity of the team (the operator's only with
/// --mission-only) in opt.pki is valid for `domain`, so that a bad file is a
/// reason here, not a child that dies with Fast DDS's "initialization error".
Check check_identities(const Options& opt, const TeamConfig& cfg, int domain);
/// The advice against --discovery multicast for a team this large, or empty.
std::string discovery_advice(const Options& opt, const TeamConfig& cfg);
/// --netns and --discovery-server: `dep` filled in (after the namespaces
/// are checked, discovery_advice() is said on stderr), ROS_DISCOVERY_SERVER set,
/// and this process moved into PREFIX-launch (before any thread exists:
/// every thread Fast DDS makes inherits it).
Check deployment(const Options& opt, const TeamConfig& cfg, Deployment& dep);
/// The domain lock: --domain N if free, else any free id the team's ports fit.
Check lock_domain(const Options& opt, const TeamConfig& cfg, std::optional<DomainLock>& lock);

}  // namespace continuum::launch

// --dds-profile FILE, shared by every program that creates a participant.
#pragma once

#include <string>

namespace continuum::dds {

/// Makes `path` this process's Fast DDS XML profile: it becomes
/// FASTRTPS_DEFAULT_PROFILES_FILE (which Participant loads, so the flag wins over
/// an inherited variable) and is parsed now, so a missing or malformed file is
/// a bad-input error before any participant exists. Returns the reason on
/// failure, empty on success.
std::string use_profile_file(const std::string& path);

/// Fast DDS logs to stdout by default, where a node's --json summary goes:
/// from the first call on, every kind of its log goes to stderr. Called by
/// use_profile_file and by every Participant; idempotent.
void log_to_stderr();

}  // namespace continuum::dds

// The RTPS ports a participant binds (DDSI-RTPS 2.2, 9.6.1.1, with Fast DDS's
// default gains and offsets) and how many participants one host holds.
#pragma once

#include <algorithm>

namespace continuum::dds {

inline constexpr int kPortBase = 7400;
inline constexpr int kDomainIdGain = 250;
inline constexpr int kParticipantIdGain = 2;
inline constexpr int kUserUnicastOffset = 11;  ///< the largest of the four offsets
inline constexpr int kMaxPort = 65535;

/// Participant ids a participant tries on one host before it gives up on its
/// unicast ports (Fast DDS's mutation_tries). Fast DDS's default, 100, left
/// the 102nd participant of a host without unicast ports: a 100-agent team
/// (plus simulator, monitor and launcher) never finished discovery.
inline constexpr int kParticipantIdTries = 1000;

/// The highest port participant `participant_id` binds on `domain_id`: its
/// user-traffic unicast port.
constexpr int highest_port(int domain_id, int participant_id) {
  return kPortBase + kDomainIdGain * domain_id + kUserUnicastOffset +
         kParticipantIdGain * participant_id;
}

/// The highest domain id (at most 232) on which `participants` participants
/// on one host (ids 0 .. participants - 1) all have ports <= 65535; -1 if
/// none does.
constexpr int max_domain_for(int participants) {
  const int last_id = std::max(participants, 1) - 1;
  const int room = kMaxPort - highest_port(0, last_id);
  return room < 0 ? -1 : std::min(232, room / kDomainIdGain);
}

}  // namespace continuum::dds

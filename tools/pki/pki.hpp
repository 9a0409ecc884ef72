// The DDS-free part of continuum-pki: a team's PKI for DDS Security (docs/security.md).
// An identity CA and a permissions CA (or one CA for both), one identity per
// process of the team with its certificate, key and signed permissions, and the
// signed governance; the grants come from dds::team_grants, i.e. from the same
// topic-name functions the nodes use.
#pragma once

#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/dds/grants.hpp"

namespace continuum::pki {

class PkiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PkiOptions {
  std::string dir;         ///< created (0700); must not exist or be empty
  bool single_ca = false;  ///< one CA signs identities and documents
  /// Start of every certificate's and grant's validity; default: an hour ago
  /// (clock skew between hosts). Its end: start + cfg.security.validity_days.
  std::optional<std::time_t> not_before;
};

struct Identity {
  std::string name;     ///< agent<id>, sim, monitor, operator
  std::string dir;      ///< PKI/<name>: everything this process needs, nothing more
  std::string subject;  ///< RFC 2253, CN=<name>,O=<organization>
  dds::Grant grant;
};

struct Pki {
  std::string dir;
  std::string identity_ca;     ///< PKI/ca/identity_ca.pem
  std::string permissions_ca;  ///< PKI/ca/permissions_ca.pem
  std::string governance;      ///< PKI/governance.p7s
  std::time_t not_before = 0, not_after = 0;
  std::vector<Identity> identities;
};

/// Writes the PKI of `cfg` (cfg.security: protection, domains, validity, organization).
/// Throws PkiError naming the file and the reason.
Pki create_pki(const TeamConfig& cfg, const PkiOptions& opt);

/// Subject of an identity in RFC 2253 order (most specific first), as Fast DDS
/// compares it with a grant's subject_name.
std::string subject_name(const SecurityParams& s, const std::string& identity);
/// The governance document: unauthenticated participants refused, join, read
/// and write access control on, discovery and liveliness protected, data and
/// submessages protected by s.protection, on s.domains.
std::string governance_xml(const SecurityParams& s);
/// One identity's permissions: its topics, default DENY, valid [from, until].
std::string permissions_xml(const dds::Grant& g, const std::string& subject,
                            const SecurityParams& s, std::time_t from, std::time_t until);
/// Signs `text` as `openssl smime -sign -text` does (clear-signed S/MIME) with
/// the CA's certificate and key, into `out` (mode 0644).
void sign_document(const std::string& text, const std::string& ca_cert, const std::string& ca_key,
                   const std::string& out);
/// Where the CA's private key of `ca_cert` is (PKI/ca/X.pem -> PKI/ca/X.key.pem).
std::string ca_key_file(const std::string& ca_cert);

/// What --json prints: the directory, the CAs, the governance, the validity
/// and each identity with its directory, subject and topics.
std::string pki_json(const Pki& p);

}  // namespace continuum::pki

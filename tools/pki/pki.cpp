#include "pki.hpp"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "continuum/dds/openssl.hpp"
#include "continuum/dds/security.hpp"

namespace continuum::pki {

namespace fs = std::filesystem;

namespace {

using namespace dds::ssl;

[[noreturn]] void fail(const std::string& what) {
  throw PkiError(what + " (" + dds::openssl_error() + ")");
}

/// Writes `data` to `path` with `mode`, replacing nothing: a PKI is made once.
void write_file(const std::string& path, const std::string& data, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) throw PkiError(path + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw PkiError(path + ": " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fchmod(fd, mode);  // the umask must not widen or narrow it
  if (::close(fd) != 0) throw PkiError(path + ": " + std::strerror(errno));
}

KeyPtr new_key() {
  // ECDSA P-256: what PKI-DH signs with fastest (ECDSA-SHA256), and small.
  KeyPtr key(EVP_EC_gen("P-256"));
  if (!key) fail("cannot generate an EC P-256 key");
  return key;
}

std::string key_pem(EVP_PKEY* key) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1)
    fail("cannot write a private key");
  return bio_text(bio.get());
}

std::string cert_pem(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509(bio.get(), cert) != 1) fail("cannot write a certificate");
  return bio_text(bio.get());
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext || X509_add_ext(cert, ext, -1) != 1) fail("cannot add a certificate extension");
  X509_EXTENSION_free(ext);
}

/// A certificate for `key` named CN=cn,O=org, signed by issuer (itself when null).
X509Ptr new_cert(EVP_PKEY* key, const std::string& cn, const std::string& org, X509* issuer,
                 EVP_PKEY* issuer_key, std::time_t from, std::time_t until) {
  X509Ptr cert(X509_new());
  X509_set_version(cert.get(), 2);
  unsigned char serial[16];
  RAND_bytes(serial, sizeof serial);
  serial[0] &= 0x7f;  // a positive serial number
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  ASN1_TIME_set(X509_getm_notBefore(cert.get()), from);
  ASN1_TIME_set(X509_getm_notAfter(cert.get()), until);
  X509_NAME* name = X509_get_subject_name(cert.get());
  // Added least specific first, so that RFC 2253 (which reverses) prints CN first.
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(org.c_str()), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(cert.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(cert.get(), key);
  X509* signer = issuer ? issuer : cert.get();
  if (issuer) {
    add_ext(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(cert.get(), signer, NID_key_usage, "critical,digitalSignature");
  } else {
    add_ext(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_ext(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  }
  add_ext(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer ? issuer_key : key, EVP_sha256()) == 0)
    fail("cannot sign the certificate of " + cn);
  return cert;
}

X509Ptr read_cert(const std::string& path) {
  std::string why;
  X509Ptr c = read_certificate(path, &why);
  if (!c) throw PkiError(path + ": " + why);
  return c;
}

KeyPtr read_key(const std::string& path) {
  std::string why;
  KeyPtr k = read_private_key(path, &why);
  if (!k) throw PkiError(path + ": " + why);
  return k;
}

std::string date_time(std::time_t t) {
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string domains_xml(const SecurityParams& s, const std::string& indent) {
  return indent + "<domains><id_range><min>" + std::to_string(s.domain_min) + "</min><max>" +
         std::to_string(s.domain_max) + "</max></id_range></domains>\n";
}

std::string topics_xml(const std::vector<std::string>& topics, const std::string& indent) {
  std::string out = indent + "<topics>\n";
  for (const auto& t : topics) out += indent + "  <topic>" + t + "</topic>\n";
  return out + indent + "</topics>\n";
}

void make_dir(const fs::path& d) {
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw PkiError(d.string() + ": cannot create (" + ec.message() + ")");
  if (::chmod(d.c_str(), 0700) != 0) throw PkiError(d.string() + ": " + std::strerror(errno));
}

void copy_file(const std::string& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw PkiError(from + ": cannot read");
  write_file(to.string(), ss.str(), 0644);
}

}  // namespace

std::string subject_name(const SecurityParams& s, const std::string& identity) {
  return "CN=" + identity + ",O=" + s.organization;
}

std::string governance_xml(const SecurityParams& s) {
  const std::string kind = s.protection == Protection::kSign ? "SIGN" : "ENCRYPT";
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << domains_xml(s, "      ")
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>" << kind << "</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>" << kind << "</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>" << kind << "</metadata_protection_kind>\n"
    << "          <data_protection_kind>" << kind << "</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

std::string permissions_xml(const dds::Grant& g, const std::string& subject,
                            const SecurityParams& s, std::time_t from, std::time_t until) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << g.identity << "\">\n"
    << "      <subject_name>" << subject << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << date_time(from) << "</not_before>\n"
    << "        <not_after>" << date_time(until) << "</not_after>\n"
    << "      </validity>\n"
    << "      <allow_rule>\n"
    << domains_xml(s, "        ");
  if (!g.publish.empty())
    x << "        <publish>\n" << topics_xml(g.publish, "          ") << "        </publish>\n";
  if (!g.subscribe.empty())
    x << "        <subscribe>\n"
      << topics_xml(g.subscribe, "          ") << "        </subscribe>\n";
  x << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

void sign_document(const std::string& text, const std::string& ca_cert, const std::string& ca_key,
                   const std::string& out) {
  X509Ptr cert = read_cert(ca_cert);
  KeyPtr key = read_key(ca_key);
  BioPtr in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  // openssl smime -sign -text: detached (clear-signed), text canonicalised.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Pkcs7Ptr p7(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags));
  if (!p7) fail(out + ": cannot sign");
  BioPtr mem(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(mem.get(), p7.get(), in.get(), flags) != 1) fail(out + ": cannot write");
  write_file(out, bio_text(mem.get()), 0644);
}

std::string ca_key_file(const std::string& ca_cert) {
  fs::path p(ca_cert);
  return (p.parent_path() / (p.stem().string() + ".key.pem")).string();
}

Pki create_pki(const TeamConfig& cfg, const PkiOptions& opt) {
  const SecurityParams& sec = cfg.security;
  if (opt.dir.empty()) throw PkiError("no PKI directory given");
  std::error_code ec;
  const fs::path root = fs::absolute(opt.dir, ec);
  if (fs::exists(root, ec) && !(fs::is_directory(root, ec) && fs::is_empty(root, ec)))
    throw PkiError(root.string() +
                   ": exists and is not an empty directory (a PKI is created "
                   "once; remove it or name a new one)");
  make_dir(root);
  make_dir(root / "ca");

  Pki p;
  p.dir = root.string();
  p.not_before = opt.not_before.value_or(std::time(nullptr) - 3600);
  p.not_after = p.not_before + static_cast<std::time_t>(sec.validity_days * 86400.0);

  auto make_ca = [&](const std::string& file, const std::string& cn) {
    KeyPtr key = new_key();
    X509Ptr cert =
        new_cert(key.get(), cn, sec.organization, nullptr, nullptr, p.not_before, p.not_after);
    const std::string path = (root / "ca" / file).string();
    write_file(ca_key_file(path), key_pem(key.get()), 0600);
    write_file(path, cert_pem(cert.get()), 0644);
    return path;
  };
  p.identity_ca = make_ca("identity_ca.pem", "Continuum identity CA");
  if (opt.single_ca) {
    p.permissions_ca = (root / "ca" / "permissions_ca.pem").string();
    copy_file(p.identity_ca, p.permissions_ca);
    copy_file(ca_key_file(p.identity_ca), ca_key_file(p.permissions_ca));
    ::chmod(ca_key_file(p.permissions_ca).c_str(), 0600);
  } else {
    p.permissions_ca = make_ca("permissions_ca.pem", "Continuum permissions CA");
  }
  p.governance = (root / dds::kGovernanceFile).string();
  sign_document(governance_xml(sec), p.permissions_ca, ca_key_file(p.permissions_ca), p.governance);

  X509Ptr id_ca = read_cert(p.identity_ca);
  KeyPtr id_ca_key = read_key(ca_key_file(p.identity_ca));
  for (const dds::Grant& g : dds::team_grants(cfg)) {
    Identity id{g.identity, (root / g.identity).string(), subject_name(sec, g.identity), g};
    const fs::path d(id.dir);
    make_dir(d);
    KeyPtr key = new_key();
    X509Ptr cert = new_cert(key.get(), g.identity, sec.organization, id_ca.get(), id_ca_key.get(),
                            p.not_before, p.not_after);
    write_file((d / dds::kPrivateKeyFile).string(), key_pem(key.get()), 0600);
    write_file((d / dds::kCertificateFile).string(), cert_pem(cert.get()), 0644);
    copy_file(p.identity_ca, d / dds::kIdentityCaFile);
    copy_file(p.permissions_ca, d / dds::kPermissionsCaFile);
    copy_file(p.governance, d / dds::kGovernanceFile);
    sign_document(permissions_xml(g, id.subject, sec, p.not_before, p.not_after), p.permissions_ca,
                  ca_key_file(p.permissions_ca), (d / dds::kPermissionsFile).string());
    p.identities.push_back(std::move(id));
  }
  return p;
}

std::string pki_json(const Pki& p) {
  auto iso = [](std::time_t t) { return date_time(t) + "Z"; };
  nlohmann::json j;
  j["dir"] = p.dir;
  j["identity_ca"] = p.identity_ca;
  j["permissions_ca"] = p.permissions_ca;
  j["governance"] = p.governance;
  j["not_before"] = iso(p.not_before);
  j["not_after"] = iso(p.not_after);
  j["identities"] = nlohmann::json::array();
  for (const auto& id : p.identities)
    j["identities"].push_back({{"name", id.name},
                               {"dir", id.dir},
                               {"subject", id.subject},
                               {"publish", id.grant.publish},
                               {"subscribe", id.grant.subscribe}});
  return j.dump(2);
}

}  // namespace continuum::pki

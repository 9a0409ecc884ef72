// continuum-pki's PKI and the checks every node runs on --security DIR before
// it creates its participant (no DDS here).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../e2e/run.hpp"
#include "continuum/dds/grants.hpp"
#include "continuum/dds/security.hpp"
#include "continuum/dds/topics.hpp"
#include "fixture.hpp"

namespace fs = std::filesystem;
namespace cdds = continuum::dds;
namespace topics = continuum::dds::topics;
using continuum::security_test::mode_of;
using continuum::security_test::src;
using continuum::security_test::TeamPki;
using ::testing::HasSubstr;

namespace {

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(Grants, AgentPublishesOnlyItsOwnTopicsAndReadsOnlyWhatItNeeds) {
  const auto cfg = continuum::load_team_config(src("config/five_agent_local_wind.yaml"));
  for (const auto& a : cfg.agents) {
    const cdds::Grant g = cdds::agent_grant(cfg, a.id);
    EXPECT_EQ(g.identity, "agent" + std::to_string(a.id));
    const std::string mine = "continuum/agent/" + std::to_string(a.id) + "/";
    EXPECT_EQ(g.publish.size(), 3u);
    for (const auto& t : g.publish) EXPECT_EQ(t.rfind(mine, 0), 0u) << t;
    EXPECT_TRUE(has(g.subscribe, topics::sensors(a.id)));
    EXPECT_TRUE(has(g.subscribe, topics::sim_alive()));
    EXPECT_TRUE(has(g.subscribe, topics::mission()));
    EXPECT_FALSE(has(g.publish, topics::mission()));
    for (const auto& b : cfg.agents) {
      if (b.id == a.id) continue;
      EXPECT_FALSE(has(g.subscribe, topics::sensors(b.id)));
      EXPECT_FALSE(has(g.subscribe, topics::command(b.id)));
      const bool peer = b.role == continuum::Role::kLeader ||
                        (a.role == continuum::Role::kFollower &&
                         std::count(a.neighbors.begin(), a.neighbors.end(), b.id) > 0);
      EXPECT_EQ(has(g.subscribe, topics::state(b.id)), peer) << a.id << " " << b.id;
      EXPECT_EQ(has(g.subscribe, topics::alive(b.id)), peer) << a.id << " " << b.id;
    }
  }
}

TEST(Grants, SimMonitorAndOperator) {
  const auto cfg = continuum::load_team_config(src("config/five_agent.yaml"));
  const auto sim = cdds::sim_grant(cfg), mon = cdds::monitor_grant(cfg),
             op = cdds::operator_grant(cfg);
  EXPECT_TRUE(mon.publish.empty());
  EXPECT_EQ(op.publish, (std::vector<std::string>{topics::launch_evidence(), topics::mission()}));
  EXPECT_TRUE(has(op.subscribe, topics::fault_notice()));
  EXPECT_TRUE(has(sim.publish, topics::fault_notice()));
  EXPECT_TRUE(has(sim.subscribe, topics::launch_evidence()));
  EXPECT_TRUE(has(sim.publish, topics::ground_truth()));
  EXPECT_TRUE(has(sim.publish, topics::sim_alive()));
  EXPECT_FALSE(has(sim.publish, topics::mission()));
  for (const auto& a : cfg.agents) {
    EXPECT_TRUE(has(sim.publish, topics::sensors(a.id)));
    EXPECT_TRUE(has(sim.subscribe, topics::command(a.id)));
    EXPECT_TRUE(has(sim.subscribe, topics::alive(a.id)));
    EXPECT_FALSE(has(sim.publish, topics::state(a.id)));
    EXPECT_TRUE(has(mon.subscribe, topics::state(a.id)));
  }
  EXPECT_EQ(cdds::team_grants(cfg).size(), cfg.agents.size() + 3);
}

TEST(Pki, ModesLayoutAndEveryIdentityChecksOut) {
  TeamPki t;
  EXPECT_EQ(mode_of(t.made.dir), 0700u);
  EXPECT_EQ(mode_of(continuum::pki::ca_key_file(t.made.identity_ca)), 0600u);
  EXPECT_EQ(mode_of(continuum::pki::ca_key_file(t.made.permissions_ca)), 0600u);
  ASSERT_EQ(t.made.identities.size(), 8u);
  for (const auto& id : t.made.identities) {
    EXPECT_EQ(mode_of(id.dir), 0700u) << id.dir;
    EXPECT_EQ(mode_of(t.file(id.name, cdds::kPrivateKeyFile)), 0600u);
    // An identity directory holds no CA key: it is all a container gets.
    for (const auto& e : fs::directory_iterator(id.dir))
      EXPECT_EQ(e.path().filename().string().find(".key."), std::string::npos) << e.path();
    EXPECT_EQ(cdds::check_identity_dir(id.dir, 7, id.name), "") << id.name;
    // check_identity_dir checked the certificate's CN; its grant names the whole subject.
    std::string err;
    EXPECT_THAT(
        cdds::verify_signed(t.file(id.name, cdds::kPermissionsFile), t.made.permissions_ca, &err),
        HasSubstr("<subject_name>CN=" + id.name + ",O=Continuum</subject_name>"))
        << err;
  }
}

TEST(Pki, DocumentsSayWhatTheIssueAsks) {
  TeamPki t("config/five_agent.yaml", {"security.protection=sign", "security.domains=[3, 9]"});
  std::string err;
  const std::string gov = cdds::verify_signed(t.made.governance, t.made.permissions_ca, &err);
  ASSERT_FALSE(gov.empty()) << err;
  EXPECT_THAT(gov, HasSubstr("<allow_unauthenticated_participants>false"));
  EXPECT_THAT(gov, HasSubstr("<enable_join_access_control>true"));
  EXPECT_THAT(gov, HasSubstr("<enable_read_access_control>true"));
  EXPECT_THAT(gov, HasSubstr("<enable_write_access_control>true"));
  EXPECT_THAT(gov, HasSubstr("<discovery_protection_kind>SIGN"));
  EXPECT_THAT(gov, HasSubstr("<liveliness_protection_kind>SIGN"));
  EXPECT_THAT(gov, HasSubstr("<data_protection_kind>SIGN"));
  EXPECT_THAT(gov, HasSubstr("<min>3</min><max>9</max>"));
  const std::string perm =
      cdds::verify_signed(t.file("agent4", cdds::kPermissionsFile), t.made.permissions_ca, &err);
  EXPECT_THAT(perm, HasSubstr("<subject_name>CN=agent4,O=Continuum</subject_name>"));
  EXPECT_THAT(perm, HasSubstr("<default>DENY</default>"));
  EXPECT_THAT(perm, HasSubstr("<topic>continuum/agent/4/state</topic>"));
  EXPECT_EQ(cdds::check_identity_dir(t.identity("agent4"), 2, "agent4"),
            t.file("agent4", cdds::kGovernanceFile) + ": domain 2 is outside its domains (3..9)");
  TeamPki enc;
  EXPECT_THAT(cdds::verify_signed(enc.made.governance, enc.made.permissions_ca, &err),
              HasSubstr("<data_protection_kind>ENCRYPT"));
}

TEST(Pki, SingleCa) {
  TeamPki t("config/five_agent.yaml", {}, {"", true, {}});
  EXPECT_EQ(cdds::check_identity_dir(t.identity("sim"), 0, "sim"), "");
  // One CA: the permissions CA is the identity CA's certificate.
  auto text = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_FALSE(text(t.made.identity_ca).empty());
  EXPECT_EQ(text(t.made.permissions_ca), text(t.made.identity_ca));
}

// Every bad input names the file and the reason.
class BadIdentity : public ::testing::Test {
 protected:
  TeamPki t;
  TeamPki other;  // another team's CAs: an intruder's
  std::string dir = t.identity("agent2");
  std::string file(const char* f) const { return dir + "/" + f; }
  void replace(const char* f, const std::string& from) {
    fs::remove(file(f));
    fs::copy_file(from, file(f));
  }
  std::string check(int domain = 5) const {
    return cdds::check_identity_dir(dir, domain, "agent2");
  }
};

TEST_F(BadIdentity, Missing) {
  fs::remove(file(cdds::kPermissionsFile));
  EXPECT_EQ(check(), file(cdds::kPermissionsFile) + ": missing");
  EXPECT_THAT(cdds::check_identity_dir(dir + "/nope", 5, ""), HasSubstr("not a directory"));
}

TEST_F(BadIdentity, Unreadable) {
  fs::remove(file(cdds::kCertificateFile));
  fs::create_directory(file(cdds::kCertificateFile));
  EXPECT_EQ(check(), file(cdds::kCertificateFile) + ": not a regular file");
}

TEST_F(BadIdentity, Garbage) {
  std::ofstream(file(cdds::kCertificateFile)) << "not a certificate\n";
  EXPECT_THAT(check(), HasSubstr(file(cdds::kCertificateFile) + ": not a PEM X.509 certificate"));
  replace(cdds::kCertificateFile, t.file("agent2", cdds::kIdentityCaFile));
  std::ofstream(file(cdds::kPrivateKeyFile)) << "-----BEGIN PRIVATE KEY-----\nxx\n";
  EXPECT_THAT(check(), HasSubstr(file(cdds::kPrivateKeyFile) + ": not a PEM private key"));
}

TEST_F(BadIdentity, CertificateFromAnotherCa) {
  replace(cdds::kCertificateFile, other.file("agent2", cdds::kCertificateFile));
  replace(cdds::kPrivateKeyFile, other.file("agent2", cdds::kPrivateKeyFile));
  EXPECT_THAT(check(), HasSubstr(file(cdds::kCertificateFile) + ": "));
  EXPECT_THAT(check(), HasSubstr("not signed by identity_ca.pem"));
}

TEST_F(BadIdentity, KeyOfAnotherIdentity) {
  replace(cdds::kPrivateKeyFile, t.file("agent1", cdds::kPrivateKeyFile));
  EXPECT_EQ(check(), file(cdds::kPrivateKeyFile) + ": not the key of cert.pem");
}

TEST_F(BadIdentity, Expired) {
  TeamPki old("config/five_agent.yaml", {"security.validity_days=1"},
              {"", false, std::time(nullptr) - 3 * 86400});
  dir = old.identity("agent2");
  // The CA expired with it; either is named with its file.
  EXPECT_THAT(check(), HasSubstr(".pem: certificate has expired"));
  EXPECT_THAT(check(), HasSubstr(dir));
  // Not yet valid: checked at a time before the start.
  EXPECT_THAT(cdds::check_identity(cdds::identity_files(t.identity("agent2")), 5, "agent2",
                                   std::time(nullptr) - 2 * 86400),
              HasSubstr(".pem: certificate is not yet valid"));
}

TEST_F(BadIdentity, ExpiredGrantWithAValidCertificate) {
  const auto& g = t.made.identities[1];  // agent2
  ASSERT_EQ(g.name, "agent2");
  const std::time_t now = std::time(nullptr);
  fs::remove(file(cdds::kPermissionsFile));
  continuum::pki::sign_document(
      continuum::pki::permissions_xml(g.grant, g.subject, t.cfg.security, now - 7200, now - 3600),
      t.made.permissions_ca, continuum::pki::ca_key_file(t.made.permissions_ca),
      file(cdds::kPermissionsFile));
  EXPECT_EQ(check(), file(cdds::kPermissionsFile) +
                         ": the grant for CN=agent2,O=Continuum has expired (not_after)");
}

TEST_F(BadIdentity, PermissionsSignedByAnotherCa) {
  replace(cdds::kPermissionsFile, other.file("agent2", cdds::kPermissionsFile));
  EXPECT_THAT(check(), HasSubstr(file(cdds::kPermissionsFile) +
                                 ": its signature does not verify against permissions_ca.pem"));
  replace(cdds::kGovernanceFile, other.file("agent2", cdds::kGovernanceFile));
  EXPECT_THAT(check(), HasSubstr(file(cdds::kGovernanceFile) + ": its signature does not verify"));
  std::ofstream(file(cdds::kGovernanceFile)) << "<dds/>\n";
  EXPECT_THAT(check(), HasSubstr(file(cdds::kGovernanceFile) + ": not an S/MIME signed document"));
}

TEST_F(BadIdentity, SubjectMismatch) {
  // agent1's permissions with agent2's certificate: no grant for agent2's subject.
  replace(cdds::kPermissionsFile, t.file("agent1", cdds::kPermissionsFile));
  EXPECT_EQ(check(), file(cdds::kPermissionsFile) +
                         ": no grant for CN=agent2,O=Continuum (the certificate's subject); it "
                         "has grants for: CN=agent1,O=Continuum");
  // agent1's whole identity given to the process that flies agent 2.
  dir = t.identity("agent1");
  EXPECT_EQ(check(), t.file("agent1", cdds::kCertificateFile) +
                         ": subject CN=agent1,O=Continuum is not the identity of agent2 "
                         "(CN=agent2)");
}

TEST_F(BadIdentity, DomainOutsideTheGovernance) {
  TeamPki narrow("config/five_agent.yaml", {"security.domains=[10, 20]"});
  dir = narrow.identity("agent2");
  EXPECT_EQ(check(9), file(cdds::kGovernanceFile) + ": domain 9 is outside its domains (10..20)");
  EXPECT_EQ(check(20), "");
}

TEST(PkiCli, HelpJsonAndBadInput) {
  using continuum::test::run;
  const std::string exe = continuum::security_test::bin("continuum-pki");
  EXPECT_EQ(run({exe, "--help"}).status, 0);
  continuum::launch::TempDir tmp("continuum-pki-cli");
  const std::string dir = tmp.path() + "/team";
  auto r = run({exe, src("config/five_agent.yaml"), "--out", dir, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["identities"].size(), 8u);
  EXPECT_EQ(j["identities"][0]["name"], "agent1");
  EXPECT_EQ(j["identities"][0]["publish"].size(), 3u);
  EXPECT_EQ(mode_of(dir), 0700u);
  // A PKI is made once: an existing one is never overwritten.
  r = run({exe, src("config/five_agent.yaml"), "--out", dir});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("exists and is not an empty directory"));
  r = run({exe, src("config/five_agent.yaml"), "--out", tmp.path() + "/x", "--set",
           "security.protection=none"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("expected encrypt or sign"));
  EXPECT_EQ(run({exe, "/nonexistent.yaml", "--out", tmp.path() + "/y"}).status, 2);
}

}  // namespace

namespace {

// --emit-compose --secure: every service mounts its own identity, read only, and no CA key.
TEST(SecureCompose, EachServiceMountsItsOwnIdentityOnly) {
  using continuum::test::run;
  continuum::launch::TempDir tmp("continuum-compose-pki");
  const std::string file = tmp.path() + "/team.yml";
  const auto r = run({continuum::security_test::bin("continuum-launch"),
                      src("config/five_agent.yaml"), "--emit-compose", file, "--secure"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(file + ".pki/ca/identity_ca.key.pem"));
  const YAML::Node y = YAML::LoadFile(file);
  int services = 0;
  for (const auto& s : y["services"]) {
    const std::string name = s.first.as<std::string>();
    const std::string id = name == "mission" ? "operator" : name;
    std::vector<std::string> pki_mounts;
    for (const auto& v : s.second["volumes"])
      if (v.as<std::string>().find("/opt/continuum/pki") != std::string::npos)
        pki_mounts.push_back(v.as<std::string>());
    ASSERT_EQ(pki_mounts.size(), 1u) << name;
    EXPECT_EQ(pki_mounts[0], file + ".pki/" + id + ":/opt/continuum/pki/" + id + ":ro");
    std::vector<std::string> cmd;
    for (const auto& c : s.second["command"]) cmd.push_back(c.as<std::string>());
    const auto at = std::find(cmd.begin(), cmd.end(), name == "mission" ? "--pki" : "--security");
    ASSERT_NE(at, cmd.end()) << name;
    EXPECT_EQ(*(at + 1), name == "mission" ? "/opt/continuum/pki" : "/opt/continuum/pki/" + id);
    ++services;
  }
  EXPECT_EQ(services, 8);  // sim, five agents, monitor, mission
}

}  // namespace

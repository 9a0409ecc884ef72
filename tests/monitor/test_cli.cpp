// continuum-monitor's command line: help, and exit status 2 on bad input
// before any DDS entity exists (the DDS run is the end-to-end tests').
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

const std::string kMonitor = std::string(CONTINUUM_BIN_DIR) + "/continuum-monitor";

struct Result {
  int status = -1;
  std::string output;
};

// redirect: where stderr goes ("2>&1": with stdout).
Result run(const std::string& args, const std::string& redirect = "2>&1") {
  const std::string cmd = kMonitor + " " + args + " " + redirect;
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

class MonitorCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("continuum_monitor_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    config_ = (dir_ / "team.yaml").string();
    std::ofstream(config_) << "team: {dimension: 2, epsilon: 0.28, delta: 0.4, altitude: 1.5}\n"
                              "agents:\n"
                              "  - {id: 1, role: leader, position: [0.0, 0.0]}\n"
                              "plan:\n"
                              "  waypoints:\n"
                              "    - leaders: {1: [0.0, 0.0]}\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  std::string config_;
};

}  // namespace

TEST_F(MonitorCli, HelpNamesTheOptionsAndExitsZero) {
  const Result r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--config", "--domain", "--json", "--json-file", "--log", "--live",
                          "--no-live", "--timeout", "--no-truth", "--set"})
    EXPECT_NE(r.output.find(opt), std::string::npos) << opt;
}

TEST_F(MonitorCli, BadInputIsExitTwoWithAMessage) {
  Result r = run("--config " + (dir_ / "missing.yaml").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos);

  r = run("--config " + config_ + " --domain 233");
  EXPECT_EQ(r.status, 2);

  r = run("--config " + config_ + " --set team.delta=-1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("team.yaml:1:"), std::string::npos) << r.output;  // file:line:col
  EXPECT_NE(r.output.find("team.delta"), std::string::npos);

  r = run("--config " + config_ + " --log " + (dir_ / "no/such/dir/f.csv").string());
  EXPECT_EQ(r.status, 2);
  r = run("--config " + config_ + " --live --no-live");
  EXPECT_EQ(r.status, 2);
  r = run("--config " + config_ + " --timeout -1");
  EXPECT_EQ(r.status, 2);
}

// Fast DDS's own log goes to stderr, so that with --json stdout holds the
// summary alone: a malformed profile's parser errors (Fast DDS says them on
// stdout by default) are said on stderr beside the monitor's message.
TEST_F(MonitorCli, FastDdsLogGoesToStderrNotStdout) {
  const std::string profile = (dir_ / "bad.xml").string();
  std::ofstream(profile)
      << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<dds><profiles "
         "xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><transport_descriptors>"
         "<transport_descriptor><transport_id>t</transport_id><type>UDPv4</type>"
         "<no_such_element>1</no_such_element></transport_descriptor></transport_descriptors>"
         "</profiles></dds>\n";
  const std::string err = (dir_ / "stderr.txt").string();
  const Result r =
      run("--config " + config_ + " --dds-profile " + profile + " --json --no-live", "2>" + err);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "");
  std::ifstream in(err);
  const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("XMLPARSER"), std::string::npos) << said;
  EXPECT_NE(said.find("no_such_element"), std::string::npos) << said;
  EXPECT_NE(said.find(profile + " is not a valid Fast DDS XML profile"), std::string::npos) << said;
}

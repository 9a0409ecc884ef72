// How long a killed process's liveliness takes to be reported lost, with
// AUTOMATIC liveliness (Fast DDS 2.9.1: not at all once three or more
// processes assert, eProsima/Fast-DDS#4373) and with the MANUAL_BY_TOPIC
// token the project uses instead (continuum/dds/alive.hpp). Spawns `--writers`
// copies of itself, each one writer asserting its liveliness; this process
// watches them all, kills the first with SIGKILL and waits `--watch` seconds
// for the report. Prints JSON (docs/reliability.md).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "continuum/dds/dds.hpp"
#include "continuumPubSubTypes.h"

namespace cdds = continuum::dds;
namespace fdds = eprosima::fastdds::dds;
using Alive = continuum::msg::Alive;
using AliveT = continuum::msg::AlivePubSubType;
using Clock = std::chrono::steady_clock;

namespace {

fdds::LivelinessQosPolicyKind kind_of(const std::string& k) {
  return k == "automatic" ? fdds::AUTOMATIC_LIVELINESS_QOS : fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
}

template <class Q>
void liveliness(Q& q, const std::string& kind, double lease_s) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.data_sharing().off();
  q.liveliness().kind = kind_of(kind);
  q.liveliness().lease_duration = cdds::duration(lease_s);
}

std::string topic(int i) { return "bench/liveliness/" + std::to_string(i); }

// One writer process: asserts (MANUAL_BY_TOPIC) or lets Fast DDS assert
// (AUTOMATIC, every lease/3) until killed.
int writer(int domain, int index, const std::string& kind, double lease_s) {
  cdds::Participant p(domain, "bench-liveliness-writer");
  fdds::DataWriterQos q;
  p.publisher()->get_default_datawriter_qos(q);
  liveliness(q, kind, lease_s);
  q.liveliness().announcement_period = cdds::duration(lease_s / 3.0);
  cdds::MatchCounter listener(topic(index));
  fdds::DataWriter* w =
      p.publisher()->create_datawriter(p.topic<AliveT>(topic(index)), q, &listener);
  if (!w) return 1;
  for (;;) {
    if (kind != "automatic") w->assert_liveliness();
    std::this_thread::sleep_for(std::chrono::duration<double>(lease_s / 3.0));
  }
}

struct Watcher : fdds::DataReaderListener {
  std::mutex m;
  bool alive = false;
  std::optional<Clock::time_point> lost_at;
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    std::lock_guard<std::mutex> lock(m);
    if (s.alive_count_change > 0) alive = true;
    if (s.not_alive_count_change > 0 && !lost_at) lost_at = Clock::now();
  }
};

nlohmann::json trial(const std::string& self, int domain, const std::string& kind, int writers,
                     double lease_s, double watch_s) {
  cdds::Participant p(domain, "bench-liveliness-watcher");
  std::vector<std::unique_ptr<Watcher>> watchers;
  std::vector<fdds::DataReader*> readers;
  for (int i = 0; i < writers; ++i) {
    fdds::DataReaderQos q;
    p.subscriber()->get_default_datareader_qos(q);
    liveliness(q, kind, lease_s);
    watchers.push_back(std::make_unique<Watcher>());
    readers.push_back(
        p.subscriber()->create_datareader(p.topic<AliveT>(topic(i)), q, watchers.back().get()));
  }
  std::vector<pid_t> pids;
  for (int i = 0; i < writers; ++i) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string d = std::to_string(domain), n = std::to_string(i),
                        l = std::to_string(lease_s);
      ::execl(self.c_str(), self.c_str(), "--writer", n.c_str(), "--kind", kind.c_str(), "--domain",
              d.c_str(), "--lease", l.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    pids.push_back(pid);
  }
  auto all_alive = [&] {
    for (auto& w : watchers) {
      std::lock_guard<std::mutex> lock(w->m);
      if (!w->alive) return false;
    }
    return true;
  };
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while (!all_alive() && Clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  nlohmann::json out{{"kind", kind}};
  if (!all_alive()) {
    out["error"] = "the writers were not all alive within 20 s";
  } else {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto killed = Clock::now();
    ::kill(pids[0], SIGKILL);
    std::this_thread::sleep_for(std::chrono::duration<double>(watch_s));
    std::lock_guard<std::mutex> lock(watchers[0]->m);
    out["reported"] = watchers[0]->lost_at.has_value();
    out["after_s"] =
        watchers[0]->lost_at
            ? nlohmann::json(std::chrono::duration<double>(*watchers[0]->lost_at - killed).count())
            : nlohmann::json(nullptr);
    int false_losses = 0;
    for (std::size_t i = 1; i < watchers.size(); ++i) {
      std::lock_guard<std::mutex> l(watchers[i]->m);
      false_losses += watchers[i]->lost_at ? 1 : 0;
    }
    out["others_reported_lost"] = false_losses;
  }
  for (pid_t pid : pids) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  for (std::size_t i = 0; i < readers.size(); ++i) {
    readers[i]->set_listener(nullptr);
    p.subscriber()->delete_datareader(readers[i]);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Time for a killed process's liveliness to be reported lost, AUTOMATIC against "
      "MANUAL_BY_TOPIC (Fast DDS 2.9.1); prints JSON. Set FASTRTPS_DEFAULT_PROFILES_FILE="
      "config/dds_localhost.xml to stay on this machine."};
  int domain = 78, writers = 3, writer_index = -1;
  double lease_s = 0.5, watch_s = 3.0;
  std::string kind = "both";
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--writers", writers, "writer processes (the watcher makes one more)")
      ->check(CLI::Range(1, 20));
  app.add_option("--lease", lease_s, "liveliness lease (s)")->check(CLI::PositiveNumber);
  app.add_option("--watch", watch_s, "how long to wait for the report after the kill (s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--kind", kind, "automatic, manual_by_topic or both")
      ->check(CLI::IsMember({"automatic", "manual_by_topic", "both"}));
  app.add_option("--writer", writer_index, "(internal) run as writer process N");
  CLI11_PARSE(app, argc, argv);
  if (writer_index >= 0) return writer(domain, writer_index, kind, lease_s);

  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    std::fprintf(stderr, "bench_liveliness: cannot find its own executable\n");
    return 1;
  }
  self[n] = '\0';
  nlohmann::json out{{"benchmark", "liveliness"},
                     {"processes", writers + 1},
                     {"lease_s", lease_s},
                     {"watch_s", watch_s},
                     {"trials", nlohmann::json::array()}};
  for (const std::string k : {"automatic", "manual_by_topic"}) {
    if (kind != "both" && kind != k) continue;
    std::fprintf(stderr, "bench_liveliness: %s ...\n", k.c_str());
    out["trials"].push_back(trial(self, domain, k, writers, lease_s, watch_s));
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

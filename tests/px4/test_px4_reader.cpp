// A reader that knows only PX4's definitions (px4_offboard.idl, PX4's topic
// names and QoS) joins the domain of a lockstep flight with
// vehicle.interface = px4 and sees every agent's offboard stream and its
// setpoints in NED, as a PX4 autopilot's uXRCE-DDS client would.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../e2e/run.hpp"
#include "px4_offboardPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using px4_msgs::msg::dds_::OffboardControlMode_;
using px4_msgs::msg::dds_::OffboardControlMode_PubSubType;
using px4_msgs::msg::dds_::TrajectorySetpoint_;
using px4_msgs::msg::dds_::TrajectorySetpoint_PubSubType;

constexpr int kDomain = 141;

// What one vehicle's PX4 would have read.
struct Seen {
  std::mutex m;
  int modes = 0;
  int position_modes = 0;  ///< with position control asked for
  int setpoints = 0;
  float lowest_down_m = 0.0f;  ///< most negative NED z: the highest setpoint
  float highest_north_m = -1e9f, lowest_north_m = 1e9f;
  int nan_yaw = 0;
};

template <class T>
class Listener : public fdds::DataReaderListener {
 public:
  explicit Listener(std::function<void(const T&)> f) : f_(std::move(f)) {}
  void on_data_available(fdds::DataReader* r) override {
    T sample;
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) f_(sample);
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  std::function<void(const T&)> f_;
};

TEST(Px4Reader, SeesEveryAgentsOffboardStreamAndNedSetpoints) {
  // The launcher's children load this profile (loopback only); so does this reader.
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", source("config/dds_localhost.xml").c_str(), 1);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(kDomain, fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(p, nullptr);
  fdds::TypeSupport mode_type(new OffboardControlMode_PubSubType());
  fdds::TypeSupport setpoint_type(new TrajectorySetpoint_PubSubType());
  ASSERT_EQ(std::string(mode_type.get_type_name()), "px4_msgs::msg::dds_::OffboardControlMode_");
  mode_type.register_type(p);
  setpoint_type.register_type(p);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 16;

  // The paper's five agents are PX4 instances 0..4: rt/fmu/... and rt/px4_N/fmu/...
  constexpr int kAgents = 5;
  std::vector<std::unique_ptr<Seen>> seen;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;
  std::vector<fdds::DataReader*> readers;
  std::vector<fdds::Topic*> topics;
  for (int n = 0; n < kAgents; ++n) {
    seen.push_back(std::make_unique<Seen>());
    Seen& s = *seen.back();
    const std::string prefix = n == 0 ? "rt/fmu/in/" : "rt/px4_" + std::to_string(n) + "/fmu/in/";
    fdds::Topic* mt = p->create_topic(prefix + "offboard_control_mode", mode_type.get_type_name(),
                                      fdds::TOPIC_QOS_DEFAULT);
    fdds::Topic* st = p->create_topic(prefix + "trajectory_setpoint", setpoint_type.get_type_name(),
                                      fdds::TOPIC_QOS_DEFAULT);
    ASSERT_TRUE(mt && st);
    topics.push_back(mt);
    topics.push_back(st);
    listeners.push_back(
        std::make_unique<Listener<OffboardControlMode_>>([&s](const OffboardControlMode_& m) {
          std::lock_guard<std::mutex> lock(s.m);
          ++s.modes;
          if (m.position() && !m.direct_actuator() && !m.thrust_and_torque()) ++s.position_modes;
        }));
    readers.push_back(sub->create_datareader(mt, q, listeners.back().get()));
    listeners.push_back(
        std::make_unique<Listener<TrajectorySetpoint_>>([&s](const TrajectorySetpoint_& m) {
          std::lock_guard<std::mutex> lock(s.m);
          ++s.setpoints;
          if (std::isfinite(m.position()[2]))
            s.lowest_down_m = std::min(s.lowest_down_m, m.position()[2]);
          if (std::isfinite(m.position()[0])) {
            s.highest_north_m = std::max(s.highest_north_m, m.position()[0]);
            s.lowest_north_m = std::min(s.lowest_north_m, m.position()[0]);
          }
          if (std::isnan(m.yaw())) ++s.nan_yaw;
        }));
    readers.push_back(sub->create_datareader(st, q, listeners.back().get()));
  }

  const auto r = run({bin("continuum-launch"), source("config/five_agent.yaml"), "--json",
                      "--domain", std::to_string(kDomain), "--set", "vehicle.interface=px4"},
                     300);
  EXPECT_EQ(r.status, 0) << r.err.substr(r.err.size() > 4000 ? r.err.size() - 4000 : 0);

  for (int n = 0; n < kAgents; ++n) {
    Seen& s = *seen[n];
    std::lock_guard<std::mutex> lock(s.m);
    // A lockstep flight of tens of simulated seconds at 60 exchanges per second.
    EXPECT_GT(s.modes, 600) << "instance " << n;
    EXPECT_EQ(s.position_modes, s.modes) << "instance " << n;
    EXPECT_GT(s.setpoints, 600) << "instance " << n;
    // The formation flies at 1.5 m: up is negative down in NED.
    EXPECT_LT(s.lowest_down_m, -1.2f) << "instance " << n;
    EXPECT_GT(s.lowest_down_m, -2.5f) << "instance " << n;
    // The plan moves the team: the north coordinate (ENU y) changes.
    EXPECT_GT(s.highest_north_m - s.lowest_north_m, 0.1f) << "instance " << n;
    EXPECT_EQ(s.nan_yaw, 0) << "instance " << n;
  }
  for (auto* rd : readers) sub->delete_datareader(rd);
  for (auto* t : topics) p->delete_topic(t);
  p->delete_subscriber(sub);
  factory->delete_participant(p);
}

}  // namespace

#include "continuum/fault_params.hpp"

#include <limits>

namespace continuum {

namespace {

void read_positive(const yaml::Node& n, const char* key, double& value) {
  auto c = n.optional(key);
  if (!c) return;
  const double v = c->as<double>();
  // !(v > 0) also rejects NaN; an infinite limit would switch the check off.
  if (!(v > 0.0) || v == std::numeric_limits<double>::infinity())
    c->fail("must be a finite number > 0, found " + c->raw().Scalar());
  value = v;
}

void read_probability(const yaml::Node& n, const char* key, double& value) {
  auto c = n.optional(key);
  if (!c) return;
  const double v = c->as<double>();
  if (!(v >= 0.0 && v <= 1.0))
    c->fail("must be a probability in [0, 1], found " + c->raw().Scalar());
  value = v;
}

void read_non_negative(const yaml::Node& n, const char* key, double& value) {
  auto c = n.optional(key);
  if (!c) return;
  const double v = c->as<double>();
  if (!(v >= 0.0) || v == std::numeric_limits<double>::infinity())
    c->fail("must be a finite number >= 0, found " + c->raw().Scalar());
  value = v;
}

LinkParams parse_link(const yaml::Node& n) {
  n.expect_map();
  n.allow_keys(
      {"loss_probability", "p_good_to_bad", "p_bad_to_good", "loss_in_bad", "latency", "jitter"});
  LinkParams p;
  read_probability(n, "loss_probability", p.loss_probability);
  read_probability(n, "p_good_to_bad", p.p_good_to_bad);
  read_probability(n, "p_bad_to_good", p.p_bad_to_good);
  read_probability(n, "loss_in_bad", p.loss_in_bad);
  read_non_negative(n, "latency", p.latency_s);
  read_non_negative(n, "jitter", p.jitter_s);
  return p;
}

}  // namespace

FaultParams parse_fault_params(const yaml::Node& section) {
  section.expect_map();
  section.allow_keys({"sample_max_future", "sample_max_age", "sample_max_position",
                      "sample_max_speed", "liveliness_lease", "deadline_periods", "mocap_loss_land",
                      "neighbor_link"});
  FaultParams p;
  read_positive(section, "sample_max_future", p.samples.max_future_s);
  read_positive(section, "sample_max_age", p.samples.max_age_s);
  read_positive(section, "sample_max_position", p.samples.max_position_m);
  read_positive(section, "sample_max_speed", p.samples.max_speed_m_s);
  read_positive(section, "liveliness_lease", p.liveliness_lease_s);
  read_positive(section, "deadline_periods", p.deadline_periods);
  read_positive(section, "mocap_loss_land", p.mocap_loss_land_s);
  if (auto l = section.optional("neighbor_link"); l && !l->raw().IsNull())
    p.neighbor_link = parse_link(*l);
  return p;
}

}  // namespace continuum

#include "continuum/dds/profile.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace continuum::dds {

std::string use_profile_file(const std::string& path) {
  if (::access(path.c_str(), R_OK) != 0) return "DDS profile " + path + " is not a readable file";
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    return "DDS profile " + path + " is not a valid Fast DDS XML profile";
  // Participant calls load_profiles(), which reads this variable; pointing it
  // at the same file keeps an inherited value from replacing the defaults.
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", path.c_str(), 1);
  return {};
}

}  // namespace continuum::dds

#include "continuum/dds/profile.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <memory>
#include <mutex>

namespace continuum::dds {

void log_to_stderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    namespace log = eprosima::fastdds::dds;
    auto consumer = std::make_unique<log::StdoutErrConsumer>();
    consumer->stderr_threshold(log::Log::Kind::Info);
    log::Log::ClearConsumers();
    log::Log::RegisterConsumer(std::move(consumer));
  });
}

std::string use_profile_file(const std::string& path) {
  log_to_stderr();  // the parser's errors are said on stderr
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

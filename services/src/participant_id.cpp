#include "talus/participant_id.hpp"

#include <sys/stat.h>

#include <string>

namespace talus {

int unclaimed_participant_id(uint32_t domain, const RtpsPortMapping& ports,
                             const std::function<bool(uint32_t port)>& port_claimed, int first) {
  for (int id = first < 0 ? 0 : first; id < kMaxParticipantId; ++id) {
    const auto u = static_cast<uint32_t>(id);
    const uint32_t meta = ports.metatraffic_unicast(domain, u), user = ports.user_unicast(domain, u);
    // Fast DDS exits the process on a port number past 65535.
    if (meta > 65535 || user > 65535) return -1;
    if (!port_claimed(meta) && !port_claimed(user)) return id;
  }
  return -1;
}

bool shm_port_claimed(uint32_t port, const char* shm_dir, const char* shm_domain) {
  const std::string lock = std::string(shm_dir) + "/" + shm_domain + "_port" + std::to_string(port) + "_el";
  struct stat st {};
  return ::stat(lock.c_str(), &st) == 0;
}

}  // namespace talus

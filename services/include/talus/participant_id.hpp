#pragma once
// Which DDS participant id a new Talus process takes (issue: a restarted process that nobody hears).
//
// Fast DDS 2.9's shared-memory transport names a participant's two unicast ports after its
// participant id (<shm domain>_port<N>, N the RTPS unicast port numbers of that id) and every peer
// keeps the port it opened for sending to N for as long as it runs. A process that crashed (SIGKILL,
// a segfault) leaves its ports behind as zombies: their read-exclusive lock file
// (<name>_el) is still there but nobody holds it. Fast DDS's automatic id takes the lowest id
// that is free again, i.e. the crashed process's; the new process then removes the zombie port
// and creates a new one under the same name, while the peers may go on pushing into the old
// one until it notices (a race). Seen after a controller was restarted, and the suspected cause:
// the supervisor never heard it (refused every arm for 65 s, "no heartbeat from controller"),
// or it never heard the supervisor (armed, not driving).
// So a Talus participant takes the lowest id whose ports carry no lock file at all: neither a
// live participant's (locked) nor a crashed one's (zombie). Ports closed cleanly lose their
// lock file, so their id is taken again, and a restart after a crash gets new port names.
#include <cstdint>
#include <functional>

namespace talus {

// The RTPS port mapping (RTPS 2.5 §9.6.1.1, Fast DDS PortParameters): unicast metatraffic port
// = base + domain_gain * domain + d1 + participant_gain * id, user traffic d3 in place of d1.
struct RtpsPortMapping {
  uint32_t base = 7400, domain_gain = 250, participant_gain = 2, d1 = 10, d3 = 11;
  uint32_t metatraffic_unicast(uint32_t domain, uint32_t id) const {
    return base + domain_gain * domain + d1 + participant_gain * id;
  }
  uint32_t user_unicast(uint32_t domain, uint32_t id) const {
    return base + domain_gain * domain + d3 + participant_gain * id;
  }
};

// Participant ids tried: Fast DDS's own automatic range.
inline constexpr int kMaxParticipantId = 120;

// The lowest id >= `first` for which `port_claimed` is false for both unicast ports and whose
// ports fit in 16 bits; -1 if there is none (the caller then leaves the choice to Fast DDS).
int unclaimed_participant_id(uint32_t domain, const RtpsPortMapping& ports,
                             const std::function<bool(uint32_t port)>& port_claimed, int first = 0);

// The shared-memory port `port` has a read-exclusive lock file in `shm_dir` (a live or a crashed
// participant listens on it). Fast DDS 2.9 on Linux: /dev/shm/fastrtps_port<port>_el.
bool shm_port_claimed(uint32_t port, const char* shm_dir = "/dev/shm", const char* shm_domain = "fastrtps");

}  // namespace talus

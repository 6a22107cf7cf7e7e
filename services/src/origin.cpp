#include "talus/origin.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <stdexcept>

namespace talus {
namespace {

bool parse_ipv4(const std::string& s, uint32_t& out) {
  in_addr a{};
  if (inet_pton(AF_INET, s.c_str(), &a) != 1) return false;
  out = ntohl(a.s_addr);
  return true;
}

bool loopback(uint32_t a) { return (a >> 24) == 127; }

}  // namespace

OriginPolicy parse_origin_policy(const std::vector<std::string>& rules) {
  OriginPolicy p;
  for (const auto& r : rules) {
    p.rules.push_back(r);
    if (r == "this-host") {
      p.this_host = true;
      continue;
    }
    const auto slash = r.find('/');
    uint32_t addr = 0;
    if (!parse_ipv4(r.substr(0, slash), addr)) {
      throw std::invalid_argument("'" + r + "' is neither this-host nor an IPv4 address or network a.b.c.d/n");
    }
    int bits = 32;
    if (slash != std::string::npos) {
      const std::string b = r.substr(slash + 1);
      if (b.empty() || b.size() > 2 || b.find_first_not_of("0123456789") != std::string::npos || std::stoi(b) > 32) {
        throw std::invalid_argument("'" + r + "': the prefix length must be 0..32");
      }
      bits = std::stoi(b);
    }
    const uint32_t mask = bits == 0 ? 0u : ~uint32_t{0} << (32 - bits);
    if ((addr & mask) != addr) {
      throw std::invalid_argument("'" + r + "' has host bits set beyond /" + std::to_string(bits) + " (meant " +
                                  ipv4_text(addr & mask) + "/" + std::to_string(bits) + "?)");
    }
    p.networks.push_back({addr, mask});
  }
  return p;
}

bool origin_allowed(const OriginPolicy& p, const std::vector<uint32_t>& peer, const std::vector<uint32_t>& local,
                    bool shared_memory) {
  if (p.this_host && shared_memory) return true;
  for (uint32_t a : peer) {
    for (const auto& n : p.networks) {
      if (n.contains(a)) return true;
    }
    if (!p.this_host) continue;
    if (loopback(a)) return true;
    for (uint32_t l : local) {
      if (l == a) return true;
    }
  }
  return false;
}

std::string ipv4_text(uint32_t a) {
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 255) + "." + std::to_string((a >> 8) & 255) + "." +
         std::to_string(a & 255);
}

std::vector<uint32_t> local_ipv4_addresses() {
  std::vector<uint32_t> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    out.push_back(ntohl(reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr));
  }
  freeifaddrs(list);
  return out;
}

}  // namespace talus

#pragma once
// Where an operator request may come from: a list of rules, each "this-host" (any address of
// this machine's interfaces, and loopback) or an IPv4 network "a.b.c.d/n" (or one address).
// A peer is judged by the IPv4 unicast addresses its DDS participant announces in discovery.
// Those are the peer's own claim: this keeps stray laptops and misconfigured tools from arming,
// it does not stop a peer that lies about its locators (that is what DDS Security is for).
// Pure: addresses are passed in (host byte order).
#include <cstdint>
#include <string>
#include <vector>

namespace talus {

struct Ipv4Network {
  uint32_t address = 0;  // host byte order, masked
  uint32_t mask = 0;
  bool contains(uint32_t a) const { return (a & mask) == address; }
};

struct OriginPolicy {
  bool this_host = false;
  std::vector<Ipv4Network> networks;
  std::vector<std::string> rules;  // as written, for messages
};

// "this-host" | "a.b.c.d" | "a.b.c.d/n"; throws std::invalid_argument naming the bad rule.
OriginPolicy parse_origin_policy(const std::vector<std::string>& rules);

// True when one of `peer` (the addresses the peer announces) is allowed: on a listed network,
// or (this_host) one of `local` (this machine's addresses) or loopback, or the peer announces
// a shared-memory locator (`shared_memory`: only a process on this machine can be reached so).
bool origin_allowed(const OriginPolicy& p, const std::vector<uint32_t>& peer, const std::vector<uint32_t>& local,
                    bool shared_memory = false);

// "10.0.0.5" for a host-order address.
std::string ipv4_text(uint32_t a);

// The IPv4 addresses of this machine's interfaces (getifaddrs), loopback included.
std::vector<uint32_t> local_ipv4_addresses();

}  // namespace talus

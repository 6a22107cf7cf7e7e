#pragma once
// Seeded, platform-independent random numbers for the sensor models.
// std::normal_distribution is implementation-defined (libstdc++ and libc++ give different
// streams), so Gaussian samples are produced here from the standardised mt19937_64 bits:
// the same seed gives the same noise on every compiler.

#include <cstdint>
#include <random>

namespace talus::sim {

// SplitMix64 step: turns one user seed into well-separated per-sensor stream seeds.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Seed for sensor stream `stream` derived from the frame seed `seed`.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64(seed ^ splitmix64(stream + 1));
}

class GaussianRng {
 public:
  explicit GaussianRng(std::uint64_t seed = 1) : engine_(seed) {}

  void reseed(std::uint64_t seed) {
    engine_.seed(seed);
    has_spare_ = false;
  }

  // Uniform in the open interval (0, 1): 53 random bits, never exactly 0 (log() below).
  double uniform01() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

  // Standard normal N(0,1), Box-Muller with the second value cached.
  double normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace talus::sim

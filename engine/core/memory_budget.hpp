// Refusal before allocation (issue 23): a particle count is checked against
// the memory the machine has before anything is allocated, with the
// estimate in the message. The engine's peak is 1.6 kB per particle with
// its contacts and neighbour lists (BENCHMARKS.md, "Memory per particle",
// 320,000 spheres); the estimate allows 2 kB.
#pragma once

#include <cstdint>
#include <string>

namespace soilunit {

inline constexpr std::uint64_t kBytesPerParticle = 2048;

/// MemAvailable from /proc/meminfo, or the physical memory where that is
/// missing [bytes].
std::uint64_t available_memory_bytes();

/// "" when `particles` fit in the available memory; otherwise why not, with
/// the estimate ("1000000000 particles need about 2.05 TB at 2 kB each; this
/// machine has 23.4 GB available").
std::string particles_beyond_memory(std::uint64_t particles);

/// a * b, or UINT64_MAX where the product does not fit (a count past any machine).
std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b);

}  // namespace soilunit

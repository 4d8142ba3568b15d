// Basic numeric types shared by the whole engine.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace soilunit {

using Vec3 = Eigen::Vector3d;  ///< a 3-vector in SI units (meaning given by the name that holds it)
using Mat3 = Eigen::Matrix3d;
using Index = std::uint32_t;   ///< position of a particle in the (re-sortable) particle arrays
using ParticleId = std::uint32_t;  ///< stable particle identity, never changes during a run

inline constexpr double kPi = 3.14159265358979323846;

/// Loops over fewer items than this run on one thread: below it the cost of
/// waking a thread team exceeds the work (a two-sphere impact would be 10x
/// slower on two threads). Results do not depend on it (see forces.hpp).
inline constexpr std::ptrdiff_t kMinParallelItems = 256;

}  // namespace soilunit

#pragma once
// IMU source interface (DESIGN 3, 5): timestamped angular rate and specific force in the body
// frame base_link (FLU). Drivers convert from the device's frame (DroneCAN: FRD) before a sample
// reaches this interface.

#include <Eigen/Core>
#include <cstdint>
#include <span>

namespace saflip::hal {

/// Health of an IMU source, worst first is the largest value. kStale: no sample within the
/// configured limit; kNoData: never received anything.
enum class ImuHealth : std::uint8_t { kOk, kWarning, kError, kCritical, kStale, kNoData };

struct ImuSample {
  std::int64_t t_ns = 0;                                      // CLOCK_MONOTONIC ns when the sample was received
  Eigen::Vector3d omega_flu_rad_s = Eigen::Vector3d::Zero();  // angular rate, body FLU
  Eigen::Vector3d f_flu_m_s2 = Eigen::Vector3d::Zero();       // specific force, body FLU
  ImuHealth health = ImuHealth::kOk;                          // device-reported health when the sample arrived
};

struct ImuStatus {
  ImuHealth health = ImuHealth::kNoData;
  std::int64_t last_sample_t_ns = 0;  // 0 until the first sample
  std::uint64_t samples = 0;          // delivered so far
  std::uint64_t dropped = 0;          // samples lost (malformed, missing, overflowed buffer)
};

class ImuSource {
 public:
  virtual ~ImuSource() = default;

  /// Moves the samples received since the last call into `out` (oldest first) and returns how
  /// many; 0 when none. Never blocks or allocates; O(out.size()); real-time thread.
  virtual std::size_t poll(std::int64_t now_ns, std::span<ImuSample> out) = 0;

  /// Health at `now_ns`, including staleness. O(1), no allocation; same thread as poll().
  [[nodiscard]] virtual ImuStatus status(std::int64_t now_ns) const = 0;
};

}  // namespace saflip::hal

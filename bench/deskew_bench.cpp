// BM_Deskew/<points>: core::ScanDeskew on a VLP-16-like scan (16 rings, 0.1 s sweep, a 200 Hz IMU
// turning at 30 deg/s, 4 m/s), the rotation tabulated at 1 ms knots and interpolated per point.
// BM_DeskewPerPoint/<points>: the baseline one writes first - each point's own rotation from the
// rate (an AngleAxis per point) and a full Isometry3d - in the same process, so the ratio holds
// on a noisy machine. Both move the same points to the same reference time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "saflip/core/scan_deskew.hpp"

namespace {

constexpr std::int64_t kT0 = 1'000'000'000;
constexpr std::int64_t kSweepNs = 100'000'000;
constexpr std::int64_t kRefNs = kT0 + 112'000'000;
const Eigen::Vector3d kOmega(0.0, 0.0, 30.0 * std::numbers::pi / 180.0);
const Eigen::Vector3d kVelocity(4.0, 0.0, 0.0);

struct Scan {
  explicit Scan(std::size_t n) : xyz(n), t_offset(n), valid(n, 1) {
    for (std::size_t i = 0; i < n; ++i) {
      const double az = 2.0 * std::numbers::pi * static_cast<double>(i / 16) / static_cast<double>(n / 16);
      const double range = 5.0 + static_cast<double>(i % 16);
      xyz[i] = Eigen::Vector3f(static_cast<float>(range * std::cos(az)), static_cast<float>(range * std::sin(az)),
                               static_cast<float>(i % 16) - 8.0F);
      t_offset[i] = static_cast<std::uint32_t>(static_cast<std::int64_t>(i) * kSweepNs / static_cast<std::int64_t>(n));
    }
  }
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::uint32_t> t_offset;
  std::vector<std::uint8_t> valid;
};

saflip::core::Transform mount() {
  saflip::core::Transform T = saflip::core::Transform::Identity();
  T.linear() = Eigen::AngleAxisd(10.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, 0.0, -0.1);
  return T;
}

void BM_Deskew(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scan source(n);
  Scan scan(n);
  saflip::core::ScanDeskew deskew;
  if (!deskew.init({}, mount())) {
    state.SkipWithError("init refused");
    return;
  }
  for (std::int64_t t = kT0 - 20'000'000; t <= kRefNs + 10'000'000; t += 5'000'000) {
    deskew.add_rate(t, kOmega);
  }
  const saflip::core::DeskewMotion motion{kRefNs, Eigen::Quaterniond::Identity(), kVelocity};
  for (auto _ : state) {
    state.PauseTiming();
    scan.xyz = source.xyz;  // the same input every iteration
    state.ResumeTiming();
    benchmark::DoNotOptimize(deskew.deskew({scan.xyz, scan.t_offset, scan.valid, kT0}, motion));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
}

void BM_DeskewPerPoint(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scan source(n);
  Scan scan(n);
  const saflip::core::Transform T_bs = mount();
  const saflip::core::Transform T_sb = T_bs.inverse();
  for (auto _ : state) {
    state.PauseTiming();
    scan.xyz = source.xyz;
    state.ResumeTiming();
    for (std::size_t i = 0; i < n; ++i) {
      const double dt_s = static_cast<double>(kT0 + scan.t_offset[i] - kRefNs) * 1e-9;
      saflip::core::Transform body = saflip::core::Transform::Identity();
      body.linear() = Eigen::AngleAxisd(kOmega.norm() * dt_s, kOmega.normalized()).toRotationMatrix();
      body.translation() = kVelocity * dt_s;
      scan.xyz[i] = (T_sb * body * T_bs * scan.xyz[i].cast<double>()).cast<float>();
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
}

BENCHMARK(BM_Deskew)->Arg(28800)->Arg(65536);
BENCHMARK(BM_DeskewPerPoint)->Arg(28800)->Arg(65536);

}  // namespace

// hil_imu_probe: the receiving end of HIL scenario 1. Runs saflip's DroneCAN IMU source on a real
// SocketCAN interface against `saflip can sim-imu` and checks, from outside the code under test:
//   - every sample matches the motion profile (which both sides lock to CLOCK_MONOTONIC), in FLU;
//   - the sample rate is the device's rate times the expected transfer survival;
//   - lost transfers are counted (and none without faults);
//   - after the device stops, staleness is reported within the configured limit.
// Prints one JSON report and exits 0 when every check passes, 1 otherwise, 2 on bad flags.
#include <poll.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/socketcan/socketcan.hpp"

namespace dc = saflip::drivers::can::dronecan;
namespace hal = saflip::hal;

namespace {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Independent reading of the profile CSV: rows of t, omega(3), f(3) in FLU, piecewise linear,
// periodic in CLOCK_MONOTONIC time.
struct Profile {
  std::vector<std::array<double, 7>> rows;

  bool load(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) {
      return false;
    }
    while (std::getline(in, line)) {
      std::array<double, 7> r{};
      char comma = 0;
      std::istringstream ss(line);
      ss >> r[0];
      for (std::size_t i = 1; i < r.size(); ++i) {
        ss >> comma >> r[i];
      }
      if (ss) {
        rows.push_back(r);
      }
    }
    return rows.size() >= 2;
  }

  std::array<double, 6> at(std::int64_t t_ns) const {
    const auto period_ns = static_cast<std::int64_t>(std::llround(rows.back()[0] * 1e9));
    const double t = static_cast<double>(t_ns % period_ns) / 1e9;
    std::size_t k = 0;
    while (k + 2 < rows.size() && rows[k + 1][0] <= t) {
      ++k;
    }
    const auto& a = rows[k];
    const auto& b = rows[k + 1];
    const double w = std::min(1.0, std::max(0.0, (t - a[0]) / (b[0] - a[0])));
    std::array<double, 6> v{};
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i] = a[i + 1] + w * (b[i + 1] - a[i + 1]);
    }
    return v;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"HIL probe: saflip's DroneCAN IMU source against a simulated device"};
  std::string iface;
  std::string profile_path;
  int node = 10;
  double rate_hz = 100;
  double drop = 0.0;
  double duration_s = 1.5;
  double stale_limit_s = 0.1;
  double tolerance = 0.01;  // float16 of ~10 m/s^2 is within 0.004
  double latency_s = 0.05;
  int frames_per_transfer = 7;  // RawIMU without covariance
  app.add_option("--iface", iface)->required();
  app.add_option("--profile", profile_path)->required();
  app.add_option("--node", node)->check(CLI::Range(1, 127));
  app.add_option("--rate", rate_hz)->check(CLI::PositiveNumber);
  app.add_option("--drop", drop, "frame drop probability the device was told")->check(CLI::Range(0.0, 1.0));
  app.add_option("--duration", duration_s)->check(CLI::PositiveNumber);
  app.add_option("--stale-limit", stale_limit_s)->check(CLI::PositiveNumber);
  app.add_option("--tolerance", tolerance)->check(CLI::PositiveNumber);
  app.add_option("--latency", latency_s, "allowed delay from sampling to receive stamp")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  Profile profile;
  if (!profile.load(profile_path)) {
    std::cerr << "hil_imu_probe: --profile " << profile_path << ": unreadable\n";
    return 2;
  }
  saflip::drivers::can::SocketCan bus;
  if (bus.open(iface) != saflip::drivers::can::OpenResult::kOk) {
    std::cerr << "hil_imu_probe: --iface " << iface << ": cannot open\n";
    return 2;
  }
  const auto stale_ns = static_cast<std::int64_t>(stale_limit_s * 1e9);
  const auto latency_ns = static_cast<std::int64_t>(latency_s * 1e9);
  dc::DroneCanImuSource src(
      bus, {.imu_node_id = static_cast<std::uint8_t>(node), .stale_after_ns = stale_ns, .own_node_id = 100}, now_ns());
  std::array<hal::ImuSample, 64> buf{};
  const auto wait = [&bus](int ms) {
    pollfd p{bus.fd(), POLLIN, 0};
    (void)::poll(&p, 1, ms);
  };

  nlohmann::json report;
  bool pass = true;
  const auto check = [&](const char* what, bool ok) {
    report["checks"][what] = ok;
    pass = pass && ok;
  };

  // 1. First sample and the node's first NodeStatus (health OK) within 5 s, then 0.3 s to settle.
  std::int64_t t0 = now_ns();
  while (src.status(now_ns()).health != hal::ImuHealth::kOk && now_ns() - t0 < 5'000'000'000) {
    wait(5);
    (void)src.poll(now_ns(), buf);
  }
  check("first_sample_and_node_status", src.status(now_ns()).health == hal::ImuHealth::kOk);
  t0 = now_ns();
  while (now_ns() - t0 < 300'000'000) {
    wait(5);
    (void)src.poll(now_ns(), buf);
  }

  // 2. Measurement window.
  const std::uint64_t lost0 = src.counters().lost_transfers;
  const std::uint64_t got0 = src.counters().raw_imu_transfers;
  std::uint64_t samples = 0;
  std::uint64_t mismatches = 0;
  std::uint64_t unhealthy = 0;
  double max_err = 0.0;
  const std::int64_t t_start = now_ns();
  const auto window_ns = static_cast<std::int64_t>(duration_s * 1e9);
  while (now_ns() - t_start < window_ns) {
    wait(5);
    const std::size_t n = src.poll(now_ns(), buf);
    for (std::size_t i = 0; i < n; ++i) {
      const hal::ImuSample& s = buf[i];
      // The device sampled the profile somewhat before the frame's receive stamp (scheduling in
      // the guest): take the best match within the latency allowance.
      double err = 1e9;
      for (std::int64_t back_ns = 0; back_ns <= latency_ns; back_ns += 1'000'000) {
        const auto want = profile.at(s.t_ns - back_ns);
        double e = 0.0;
        for (int a = 0; a < 3; ++a) {
          e = std::max(e, std::abs(s.omega_flu_rad_s[a] - want[static_cast<std::size_t>(a)]));
          e = std::max(e, std::abs(s.f_flu_m_s2[a] - want[static_cast<std::size_t>(a) + 3]));
        }
        err = std::min(err, e);
      }
      max_err = std::max(max_err, err);
      mismatches += err > tolerance ? 1U : 0U;
      ++samples;
    }
    unhealthy += src.status(now_ns()).health == hal::ImuHealth::kOk ? 0U : 1U;
  }
  const double measured_s = static_cast<double>(now_ns() - t_start) / 1e9;
  const double lost = static_cast<double>(src.counters().lost_transfers - lost0);
  const double got = static_cast<double>(src.counters().raw_imu_transfers - got0);
  const double survival = std::pow(1.0 - drop, frames_per_transfer);
  const double rate = static_cast<double>(samples) / measured_s;
  const double loss = got + lost > 0 ? lost / (got + lost) : 1.0;
  report["window"] = {{"samples", samples},
                      {"rate_hz", rate},
                      {"expected_rate_hz", rate_hz * survival},
                      {"lost_transfers", lost},
                      {"loss_fraction", loss},
                      {"expected_loss_fraction", 1.0 - survival},
                      {"max_error", max_err},
                      {"mismatches", mismatches},
                      {"unhealthy_polls", unhealthy},
                      {"reassembly_drops", src.reassembler().dropped_total()}};
  check("values_match_profile", samples > 0 && mismatches == 0);
  // Every transfer of the window is either delivered or counted lost: the delivered rate is the
  // device rate times the measured survival (10 % allowance: window edges, guest scheduling).
  check("rate_reflects_loss", std::abs(rate - rate_hz * (1.0 - loss)) <= 0.1 * rate_hz + 1.0);
  // The measured loss is the injected one within 4 standard deviations of a binomial count.
  const double sigma = std::sqrt(survival * (1.0 - survival) / (rate_hz * duration_s));
  check("loss_counted", std::abs(loss - (1.0 - survival)) <= 4.0 * sigma);
  check("healthy_while_running", unhealthy == 0 || drop > 0);
  if (drop > 0) {
    check("reassembly_drops_counted", src.reassembler().dropped_total() > 0);
  }

  // 3. The device stops on its own (--stop-after): staleness within the limit.
  std::int64_t t_stale = 0;
  t0 = now_ns();
  while (now_ns() - t0 < 10'000'000'000) {
    wait(2);
    (void)src.poll(now_ns(), buf);
    const hal::ImuStatus st = src.status(now_ns());
    if (st.health == hal::ImuHealth::kStale) {
      t_stale = now_ns() - st.last_sample_t_ns;
      break;
    }
  }
  report["stale_after_ms"] = static_cast<double>(t_stale) / 1e6;
  // The source turns stale exactly past the limit; the allowance is this probe's own scheduling.
  check("stale_reported_within_limit", t_stale > stale_ns && t_stale <= stale_ns + 50'000'000);
  report["pass"] = pass;
  std::cout << report.dump() << std::endl;
  return pass ? 0 : 1;
}

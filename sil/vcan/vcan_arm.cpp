// antsm-vcan-arm: the arm-controller node of one Phantom Omni on a SocketCAN interface, in
// real time: NMT master, SYNC producer at 1 kHz, heartbeat consumer, the CiA 402 enable
// sequence, and a joint-space PD with gravity compensation (firmware/control/joint_pd.hpp)
// tracking q_ref(t) = q0 + a sin(2 pi f t) once every board is enabled. The same
// ArmController object as in the SIL and on the target; this file is only its composition.
//
// Writes to --out (key = value lines): SYNCs, control steps, loop overruns, stale steps,
// the latched arm fault, the RMS and maximum tracking error after --settle seconds, and the
// time from start to operation enabled. Exit status 0 only if no fault was latched, no
// period went stale after enabling, and the RMS tracking error is below --max-rms-rad.
#include "firmware/control/joint_pd.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/node/arm_controller.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "sil/report/atomic_file.hpp"
#include "sil/sim/node_bus.hpp"
#include "sil/vcan/realtime.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>

namespace {

using Port = antsm::hal::socketcan::Port;
using antsm::Vec3;
using antsm::sil::vcan::monotonic_ns;
using Arm = antsm::node::ArmController<Port, 3>;

struct Options {
  std::string interface = "vcan0";
  double seconds = 5.0;
  double settle_s = 1.0;
  double amplitude_rad = 0.1;
  double frequency_hz = 0.5;
  double max_rms_rad = 0.02;
  std::string out;
  std::vector<double> q0{0.0, 0.6, -1.2};
};

// The joint PD as an ArmLaw, tracking the reference from the moment the drives are enabled.
struct Tracking {
  antsm::control::JointPd<antsm::model::PhantomOmni> pd;
  Vec3 q0;
  double amplitude;
  double omega;
  std::int64_t start_ns = -1;
  Vec3 last_error = Vec3::Zero();
  Vec3 step(const antsm::node::JointSample<3>& in) {
    if (start_ns < 0) {
      start_ns = in.now;
    }
    const double t = 1e-9 * static_cast<double>(in.now - start_ns);
    const Vec3 q_ref = q0 + Vec3::Constant(amplitude * std::sin(omega * t));
    const Vec3 qd_ref = Vec3::Constant(amplitude * omega * std::cos(omega * t));
    Vec3 tau;
    pd.step(in.q, in.qd, q_ref, qd_ref, tau);
    last_error = q_ref - in.q;
    return tau;
  }
};

struct Statistics {
  double sum_sq = 0.0;
  double max = 0.0;
  std::uint64_t samples = 0;
  std::int64_t enabled_after_ns = -1;
  std::uint32_t stale_after_enable = 0;
};

antsm::node::ArmControllerConfig<3> config() {
  antsm::node::ArmControllerConfig<3> c;
  c.node_id = 1;
  c.joint_nodes = {0x11, 0x12, 0x13};
  const auto l = antsm::model::PhantomOmni::limits();
  for (std::size_t k = 0; k < 3; ++k) {
    c.rated_torque_nm[k] = l.torque_max(static_cast<int>(k));
    c.counts_per_rev[k] = antsm::sil::kIdealCountsPerRev;
  }
  c.board_rpdo_transmission = antsm::node::od::kTransmissionEventDriven;  // written at boot
  return c;
}

std::string report(const Arm& arm, const Statistics& s) {
  const auto& c = arm.counters();
  std::ostringstream o;
  o << "syncs = " << c.syncs << "\n"
    << "control_steps = " << c.control_steps << "\n"
    << "loop_overruns = " << c.overruns << "\n"
    << "stale_steps = " << c.stale_steps << "\n"
    << "stale_after_enable = " << s.stale_after_enable << "\n"
    << "tx_failures = " << c.tx_failures << "\n"
    << "arm_fault = " << antsm::sil::name_of(arm.fault()) << "\n"
    << "enabled_after_ms = " << 1e-6 * static_cast<double>(s.enabled_after_ns) << "\n"
    << "tracking_samples = " << s.samples << "\n"
    << "tracking_rms_rad = "
    << (s.samples > 0 ? std::sqrt(s.sum_sq / static_cast<double>(s.samples)) : 0.0) << "\n"
    << "tracking_max_rad = " << s.max << "\n";
  return o.str();
}

int run(const Options& o) {
  auto opened = antsm::hal::socketcan::open_port({.interface = o.interface});
  if (!opened) {
    throw std::runtime_error(opened.error);
  }
  Port& port = *opened.port;
  const antsm::node::ArmControllerConfig<3> cfg = config();
  Arm arm(port, cfg);
  antsm::control::JointPd<antsm::model::PhantomOmni>::Gains g;
  g.kp = Vec3(3.0, 3.0, 3.0);
  g.kd = Vec3(0.05, 0.05, 0.05);
  Tracking law{{antsm::model::PhantomOmni{}, g},
               Vec3(o.q0[0], o.q0[1], o.q0[2]),
               o.amplitude_rad,
               2.0 * std::numbers::pi * o.frequency_hz};
  antsm::sil::vcan::install_stop_handlers();
  Statistics st;
  const std::int64_t t0 = monotonic_ns();
  arm.boot(t0);
  std::int64_t period_start = t0;
  std::uint32_t syncs = 0;
  bool stepped = true;
  std::array<Port*, 1> ports{&port};
  while (!antsm::sil::vcan::stop_requested() &&
         monotonic_ns() - t0 < static_cast<std::int64_t>(o.seconds * 1e9)) {
    const std::int64_t deadline = period_start + cfg.period * 9 / 10;
    antsm::sil::vcan::wait_any(ports, stepped ? period_start + cfg.period : deadline);
    antsm::hal::Frame f;
    while (port.receive(f)) {
      arm.on_frame(f, monotonic_ns());
    }
    const std::int64_t now = monotonic_ns();
    arm.on_tick(now);
    if (arm.counters().syncs != syncs) {  // a new period began with this SYNC
      syncs = arm.counters().syncs;
      period_start = now;
      stepped = false;
      continue;
    }
    if (!stepped && (arm.feedback_complete() || now >= deadline)) {
      const bool enabled = arm.all_enabled();
      const std::uint32_t stale = arm.counters().stale_steps;
      arm.control_step(law, period_start);
      stepped = true;
      if (enabled && st.enabled_after_ns < 0) {
        st.enabled_after_ns = now - t0;
      }
      st.stale_after_enable += enabled && arm.counters().stale_steps != stale ? 1U : 0U;
      if (enabled && law.start_ns >= 0 &&
          static_cast<double>(period_start - law.start_ns) > o.settle_s * 1e9) {
        const double e = law.last_error.norm();
        st.sum_sq += e * e;
        st.max = std::max(st.max, e);
        ++st.samples;
      }
    }
  }
  const std::string text = report(arm, st);
  std::cout << text;
  if (!o.out.empty()) {
    antsm::sil::write_file_atomically(o.out, text);
  }
  const double rms = st.samples > 0 ? std::sqrt(st.sum_sq / static_cast<double>(st.samples)) : 1e9;
  const bool ok = arm.fault() == antsm::node::ArmFault::kNone && st.stale_after_enable == 0 &&
                  st.samples > 0 && rms < o.max_rms_rad;
  return ok ? 0 : 1;
}

int parse_and_run(int argc, char** argv) {
  Options o;
  CLI::App app{"The arm-controller node of a Phantom Omni on a SocketCAN interface"};
  app.add_option("--if", o.interface, "CAN interface");
  app.add_option("--seconds", o.seconds, "run time")->check(CLI::Range(0.01, 3600.0));
  app.add_option("--settle", o.settle_s, "tracking error counted after this time, s");
  app.add_option("--amplitude", o.amplitude_rad, "reference amplitude, rad");
  app.add_option("--frequency", o.frequency_hz, "reference frequency, Hz");
  app.add_option("--max-rms-rad", o.max_rms_rad, "pass threshold of the RMS tracking error");
  app.add_option("--q0", o.q0, "reference centre, rad")->expected(3);
  app.add_option("--out", o.out, "write the results here (key = value lines)");
  CLI11_PARSE(app, argc, argv);
  return run(o);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return parse_and_run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "antsm-vcan-arm: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "antsm-vcan-arm: unknown error\n";
  }
  return 2;
}

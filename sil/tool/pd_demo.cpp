// First SIL demo: one Phantom Omni under the joint-space PD law with gravity compensation,
// tracking a joint-space sinusoid. Physics at 10 kHz (RK4), control at 1 kHz, friction (3.27)
// on the plant, torques clipped to Table 3.4.
#include "firmware/control/joint_pd.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "sil/plant/arm_plant.hpp"
#include "sil/report/csv_table.hpp"
#include "sil/report/plotter.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <numbers>

namespace {

using antsm::Vec3;
using antsm::model::PhantomOmni;

struct Reference {
  Vec3 q;
  Vec3 qd;
};

// q_ref(t) = c + a sin(w t): a slow joint-space sinusoid well inside the Table 3.4 range.
Reference reference(double t) {
  const Vec3 c(0.0, 0.8, -1.3);
  const Vec3 a(0.4, 0.3, 0.4);
  const double w = std::numbers::pi / 4.0;
  return {c + a * std::sin(w * t), a * w * std::cos(w * t)};
}

int run(const std::filesystem::path& out, double duration_s) {
  constexpr double kControlPeriod_s = 1e-3;
  antsm::sil::ArmPlant<PhantomOmni>::Config pc;
  // A light joint friction (Coulomb 0.01 N m, viscous 0.002 N m s/rad, small Stribeck bump):
  // the thesis's chapter-6 coefficients would take most of the 0.29 N m of joint 2.
  pc.friction = antsm::model::FrictionCoefficients{0.005, 50.0, 5.0, 0.01, 50.0, 0.002};
  pc.friction_mapping = antsm::sil::FrictionMapping::kJointSpace;
  pc.physics_step_s = 1e-4;
  pc.q0 = Vec3(0.3, 0.3, -0.8);
  antsm::sil::ArmPlant<PhantomOmni> plant(pc);

  antsm::control::JointPd<PhantomOmni>::Gains gains;
  gains.kp = Vec3(3.0, 3.0, 2.5);
  gains.kd = Vec3(0.10, 0.10, 0.08);
  const antsm::control::JointPd<PhantomOmni> pd(PhantomOmni(), gains);

  const auto steps = static_cast<std::size_t>(std::lround(duration_s / kControlPeriod_s));
  antsm::sil::CsvTable table(
      {"t_s", "q1", "q2", "q3", "q_ref1", "q_ref2", "q_ref3", "x", "y", "z", "x_ref", "y_ref",
       "z_ref", "tau1", "tau2", "tau3", "e_q_norm", "e_x_norm"},
      steps + 1);
  double sum_sq = 0.0;
  std::size_t counted = 0;
  std::size_t saturated = 0;
  double max_e = 0.0;
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kControlPeriod_s;
    const Reference r = reference(t);
    Vec3 tau;
    const auto status = pd.step(plant.q(), plant.qd(), r.q, r.qd, tau);
    if (status == antsm::control::StepStatus::kSaturated) {
      ++saturated;
    }
    const Vec3 x = plant.true_model().forward_kinematics(plant.q()).p;
    const Vec3 x_ref = plant.true_model().forward_kinematics(r.q).p;
    const double e_q = (r.q - plant.q()).norm();
    const double e_x = (x_ref - x).norm();
    if (t >= 2.0) {  // steady state after the initial transient
      sum_sq += e_x * e_x;
      ++counted;
      max_e = std::max(max_e, e_x);
    }
    const std::array<double, 18> row = {
        t,    plant.q()(0), plant.q()(1), plant.q()(2), r.q(0), r.q(1), r.q(2), x(0), x(1),
        x(2), x_ref(0),     x_ref(1),     x_ref(2),     tau(0), tau(1), tau(2), e_q,  e_x};
    table.append(row);
    if (!plant.advance(tau, kControlPeriod_s)) {
      std::cerr << "pd-demo: plant state became non-finite at t = " << t << " s\n";
      return 1;
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::filesystem::create_directories(out);
  table.write(out / "timeseries.csv");
  antsm::sil::plot_timeseries(
      out / "timeseries.csv", out / "tracking.png",
      "Phantom Omni, joint-space PD with gravity compensation",
      {{"joint angle [rad]", {"q1", "q2", "q3", "q_ref1", "q_ref2", "q_ref3"}},
       {"end effector [m]", {"x", "y", "z", "x_ref", "y_ref", "z_ref"}},
       {"|e_x| [m]", {"e_x_norm"}},
       {"torque [N m]", {"tau1", "tau2", "tau3"}}});
  const double rms = counted > 0 ? std::sqrt(sum_sq / static_cast<double>(counted)) : 0.0;
  std::cout << std::setprecision(3) << "pd-demo: " << duration_s << " s simulated in " << wall_s
            << " s wall (" << std::fixed << std::setprecision(0) << duration_s / wall_s
            << "x real time)\n"
            << std::scientific << std::setprecision(3)
            << "  task-space tracking error after 2 s: rms " << rms << " m, max " << max_e << " m\n"
            << "  control periods with a clipped torque: " << saturated << " of " << steps + 1
            << "\n"
            << "  wrote " << (out / "timeseries.csv").string() << " and "
            << (out / "tracking.png").string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"SIL demo: Phantom Omni under joint-space PD"};
    std::filesystem::path out = "out/pd-demo";
    double duration_s = 10.0;
    app.add_option("--out", out, "output folder")->capture_default_str();
    app.add_option("--duration", duration_s, "simulated seconds")
        ->check(CLI::Range(0.01, 3600.0))
        ->capture_default_str();
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    return run(out, duration_s);
  } catch (const std::exception& e) {
    std::cerr << "pd-demo: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "pd-demo: unknown error\n";
  }
  return 1;
}

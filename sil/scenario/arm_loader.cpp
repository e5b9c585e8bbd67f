// [[arm]]: an arm's model, start, dynamics uncertainty, friction, stiction, hard stops,
// disturbance, sensors, process noise, environment, operator force and drive objects.
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"
#include "sil/scenario/loader_parts.hpp"
#include "sil/scenario/scenario.hpp"
#include "sil/scenario/toml_reader.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace antsm::sil::detail {

ArmKind arm_kind(const std::string& s) {
  return s == "omni" ? ArmKind::kOmni : ArmKind::kTwoLink;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

model::JointLimits<3> limits3(ArmKind k) {
  model::JointLimits<3> l;
  if (k == ArmKind::kOmni) {
    return model::PhantomOmni::limits();
  }
  const auto t = model::TwoLinkPlanar::limits();
  l.position_min << t.position_min, -kInf;
  l.position_max << t.position_max, kInf;
  l.torque_max << t.torque_max, kInf;
  l.static_friction << t.static_friction, 0.0;
  return l;
}

void read_arm_dynamics(TableReader& r, ArmSpec& a) {
  if (auto u = r.optional_table("uncertainty")) {
    const Range f{0.0, 0.95, "fraction of the true value"};
    a.f_inertia = u->number_or("inertia", 0.0, f);
    a.f_coriolis = u->number_or("coriolis", 0.0, f);
    a.f_gravity = u->number_or("gravity", 0.0, f);
    u->finish();
  }
  // The ranges above keep every fraction in [0, 0.95].
  a.true_scale = model::true_scale_from_fractions(a.f_inertia, a.f_coriolis, a.f_gravity).value();
  if (auto f = r.optional_table("friction")) {
    const std::string m = f->choice("mapping", {"none", "joint", "thesis"});
    a.friction_mapping = m == "none"    ? FrictionMapping::kNone
                         : m == "joint" ? FrictionMapping::kJointSpace
                                        : FrictionMapping::kThesis;
    const auto g = f->numbers_or("gamma", {3, 6, 1, 2, 4, 1}, 6, Range{0.0, 1e4});
    a.friction = {g[0], g[1], g[2], g[3], g[4], g[5]};
    f->finish();
  }
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  if (auto s = r.optional_table("stiction")) {
    std::vector<double> table_3_4(n, 0.0);
    if (a.model == ArmKind::kOmni) {
      const auto l = model::PhantomOmni::limits();
      table_3_4 = {l.static_friction(0), l.static_friction(1), l.static_friction(2)};
    }
    const auto tau_s = s->numbers_or("static_nm", table_3_4, n, Range{0.0, 10.0, "N m"});
    StictionJoint j;
    j.coulomb_ratio = s->number_or("coulomb_ratio", j.coulomb_ratio, Range{0.0, 1.0});
    j.stribeck_velocity =
        s->number_or("stribeck_velocity", j.stribeck_velocity, Range{1e-5, 10.0, "rad/s"});
    j.breakaway_deflection =
        s->number_or("breakaway_deflection", j.breakaway_deflection, Range{1e-6, 0.1, "rad"});
    j.damping_ratio = s->number_or("damping_ratio", j.damping_ratio, Range{0.0, 10.0});
    s->finish();
    for (std::size_t k = 0; k < n; ++k) {
      StictionJoint jk = j;
      jk.tau_static = tau_s[k];
      a.stiction.push_back(jk);
    }
  }
  if (auto h = r.optional_table("hard_stops")) {
    a.hard_stops.enabled = h->boolean_or("enabled", true);
    a.hard_stops.stiffness =
        h->number_or("stiffness", a.hard_stops.stiffness, Range{0.0, 1e6, "N m/rad"});
    a.hard_stops.damping =
        h->number_or("damping", a.hard_stops.damping, Range{0.0, 1e4, "N m s/rad"});
    h->finish();
  }
}

void read_disturbance(TableReader& r, ArmSpec& a) {
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  if (auto d = r.optional_table("disturbance")) {
    const std::string k = d->choice("kind", {"none", "sinusoid", "random"});
    a.disturbance = k == "none"       ? DisturbanceKind::kNone
                    : k == "sinusoid" ? DisturbanceKind::kSinusoid
                                      : DisturbanceKind::kRandom;
    if (a.disturbance != DisturbanceKind::kNone) {
      a.disturbance_amplitude = d->numbers("amplitude_nm", n, Range{0.0, 100.0, "N m"});
    }
    if (a.disturbance == DisturbanceKind::kSinusoid) {
      a.disturbance_frequency_hz = d->number("frequency_hz", Range{0.0, 500.0, "Hz"});
      a.disturbance_phase = d->numbers_or("phase_rad", std::vector<double>(n, 0.0), n, kAnyReal);
    }
    if (a.disturbance == DisturbanceKind::kRandom) {
      a.disturbance_bandwidth_hz = d->number_or("bandwidth_hz", 1.0, Range{1e-3, 500.0, "Hz"});
    }
    a.disturbance_from_s = d->number_or("from_s", 0.0, Range{0.0, 1e6, "s"});
    a.disturbance_to_s = d->number_or("to_s", 1e300, Range{0.0, 1e300, "s"});
    if (a.disturbance_to_s <= a.disturbance_from_s) {
      d->fail("to_s", "= " + std::to_string(a.disturbance_to_s) +
                          " must be after from_s = " + std::to_string(a.disturbance_from_s));
    }
    d->finish();
  }
}

void read_sensor(TableReader& r, ArmSpec& a) {
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  if (auto s = r.optional_table("sensor")) {
    a.encoder_counts_per_rev = s->number_or("counts_per_rev", 0.0, Range{0.0, 1e9});
    if (s->has("noise_variance_rad2")) {  // the thesis gives variances (§4.3.5)
      if (s->has("noise_std_rad")) {
        s->fail("noise_variance_rad2", "and noise_std_rad are both given; expected one of them");
      }
      s->known({"noise_std_rad"});
      a.noise_std.clear();
      for (const double v : s->numbers("noise_variance_rad2", n, Range{0.0, 1.0, "rad^2"})) {
        a.noise_std.push_back(std::sqrt(v));
      }
    } else {
      s->known({"noise_variance_rad2"});
      a.noise_std =
          s->numbers_or("noise_std_rad", std::vector<double>(n, 0.0), n, Range{0.0, 1.0, "rad"});
    }
    if (auto b = s->optional_table("noise_burst")) {
      a.noise_burst_factor = b->number("factor", Range{0.0, 1e3});
      a.noise_burst_from_s = b->number("from_s", Range{0.0, 1e6, "s"});
      a.noise_burst_to_s = b->number("to_s", Range{0.0, 1e6, "s"});
      if (a.noise_burst_to_s <= a.noise_burst_from_s) {
        b->fail("to_s", "= " + std::to_string(a.noise_burst_to_s) +
                            " must be after from_s = " + std::to_string(a.noise_burst_from_s));
      }
      b->finish();
    }
    a.differentiate_velocity =
        s->choice_or("velocity", "measured", {"measured", "differentiated"}) == "differentiated";
    a.velocity_filter_tau_s = s->number_or("filter_tau_s", 0.09, Range{1e-4, 10.0, "s"});
    s->finish();
  }
  if (a.noise_std.empty()) {
    a.noise_std.assign(n, 0.0);
  }
}

void read_arm_io(TableReader& r, ArmSpec& a, const std::map<std::string, double>& constants) {
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  read_disturbance(r, a);
  read_sensor(r, a);
  if (auto p = r.optional_table("process_noise")) {
    a.position_diffusion =
        p->numbers("position_intensity_rad2_per_s", n, Range{0.0, 100.0, "rad^2/s"});
    p->finish();
  }
  if (auto e = r.optional_table("environment")) {
    a.environment.enabled = true;
    const auto diag = [&](const char* key, const char* unit) {
      const auto v = e->numbers_or(key, {0.0, 0.0, 0.0}, 3, Range{0.0, 1e7, unit});
      return Mat3(Vec3(v[0], v[1], v[2]).asDiagonal());
    };
    a.environment.damping = diag("damping", "N s/m");
    a.environment.stiffness = diag("stiffness", "N/m");
    const auto c = e->numbers_or("constant", {0.0, 0.0, 0.0}, 3, Range{-1e3, 1e3, "N"});
    a.environment.constant = Vec3(c[0], c[1], c[2]);
    a.environment.half_space = e->boolean_or("half_space", false);
    if (a.environment.half_space) {
      const auto nrm = e->numbers("normal", 3, Range{-1.0, 1.0});
      a.environment.normal = Vec3(nrm[0], nrm[1], nrm[2]);
      if (a.environment.normal.norm() < 1e-9) {
        e->fail("normal", "is zero; expected a direction");
      }
      a.environment.normal.normalize();
      a.environment.offset = e->number("offset", Range{-10.0, 10.0, "m"});
    }
    e->finish();
  }
  if (r.has("human_force")) {
    a.human_force = r.expressions("human_force", 3, constants);
  } else {
    r.known({"human_force"});
  }
}

}  // namespace

ArmSpec read_arm(TableReader r, std::size_t index, const std::map<std::string, double>& constants) {
  ArmSpec a;
  a.name = r.string_or("name", "F" + std::to_string(index + 1));
  a.model = arm_kind(r.choice("model", {"omni", "two_link"}));
  const auto n = static_cast<std::size_t>(dof_of(a.model));
  a.q0 = r.numbers("q0", n, Range{-10.0, 10.0, "rad"});
  a.qd0 = r.numbers_or("qd0", std::vector<double>(n, 0.0), n, Range{-100.0, 100.0, "rad/s"});
  const auto lim = limits3(a.model);
  for (std::size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<int>(k);
    if (a.q0[k] < lim.position_min(kk) || a.q0[k] > lim.position_max(kk)) {
      std::ostringstream s;
      s << "[" << k + 1 << "] = " << a.q0[k] << " is outside the joint range ["
        << lim.position_min(kk) << ", " << lim.position_max(kk) << "] rad of Table 3.4";
      r.fail("q0", s.str());
    }
  }
  read_arm_dynamics(r, a);
  read_arm_io(r, a, constants);
  read_drive(r, a, limits3(a.model));
  r.finish();
  return a;
}

}  // namespace antsm::sil::detail

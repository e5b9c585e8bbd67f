// [controller]: the PD baselines, the NTSM of §4.2 and the adaptive NTSM of §5.2, with the
// estimation and neighbour selection of §4.3 as sub-tables.
#include "firmware/math/ntsm_power.hpp"
#include "sil/scenario/loader_parts.hpp"

#include <numbers>
#include <string>

namespace antsm::sil::detail {

int read_alpha(TableReader& r) {
  // alpha as "7/5" (the thesis's notation) or as h of alpha = (2h+1)/(2h-1).
  if (r.has("alpha")) {
    const std::string text = r.string("alpha");
    const auto slash = text.find('/');
    int num = 0;
    int den = 0;
    try {
      num = std::stoi(text.substr(0, slash));
      den = slash == std::string::npos ? 0 : std::stoi(text.substr(slash + 1));
    } catch (const std::exception&) {
      r.fail("alpha", "= \"" + text + R"(" is not a ratio like "7/5")");
    }
    const auto e = math::NtsmExponent::from_ratio(num, den);
    if (!e) {
      r.fail("alpha", "= \"" + text +
                          "\" is not of the form (2h+1)/(2h-1) with h >= 2 (5/3, 7/5, 9/7, ...)");
    }
    return e->h();
  }
  return static_cast<int>(
      r.integer_or("alpha_h", 3, math::NtsmExponent::kMinH, math::NtsmExponent::kMaxH));
}

control::SwitchingGain read_gain(TableReader& r) {
  control::SwitchingGain g;
  g.kappa0 = r.number_or("kappa", 1.0, Range{0.0, 1e6});
  if (auto t = r.optional_table("gain")) {
    const std::string k = t->choice("kind", {"constant", "logistic", "half_logistic"});
    g.kind = k == "constant"   ? control::GainKind::kConstant
             : k == "logistic" ? control::GainKind::kFullLogistic
                               : control::GainKind::kHalfLogistic;
    g.kappa0 = t->number_or("kappa0", g.kappa0, Range{0.0, 1e6});
    g.l1 = t->number_or("l1", 0.0, Range{0.0, 1e6});
    g.l2 = t->number_or("l2", 0.0, Range{0.0, 1e6});
    g.p = t->number_or("p", 1000.0, Range{1e-6, 1e9});
    g.t_sm = t->number_or("t_sm", 0.13, Range{0.0, 1e4, "s"});
    g.base = t->number_or("base", std::numbers::e, Range{1.000001, 1e6});
    t->finish();
  }
  return g;
}

control::Switching read_switching(TableReader& r) {
  control::Switching s;
  const std::string sw = r.choice_or("switching", "sign", {"sign", "saturation", "boundary_layer"});
  s.kind = sw == "sign"         ? control::SwitchingKind::kSign
           : sw == "saturation" ? control::SwitchingKind::kSaturation
                                : control::SwitchingKind::kBoundaryLayer;
  s.delta = r.number_or("delta", 0.08, Range{1e-9, 1e6});
  return s;
}

namespace {

// [controller.estimator], [controller.energy_index], [controller.selection] (§4.3).
void read_estimation(TableReader& r, ControllerSpec& c) {
  if (auto t = r.optional_table("estimator")) {
    EstimatorSpec& e = c.estimator;
    e.enabled = t->boolean_or("enabled", true);
    e.in_loop = t->boolean_or("in_loop", true);
    e.substeps = static_cast<int>(t->integer_or("substeps", 1, 1, 100));
    e.varkappa = t->number_or("varkappa", 0.0, Range{-1e3, 1e3});
    e.mu = t->number_or("mu", 1e-3, Range{1e-6, 10.0});
    e.varsigma = t->number_or("varsigma", 2.0, Range{0.0, 1e3});
    e.measurement_variance =
        t->numbers("measurement_variance_rad2", 0, Range{1e-15, 10.0, "rad^2"});
    e.process_intensity = t->numbers("process_intensity", 0, Range{0.0, 1e6});
    e.initial_variance = t->numbers("initial_variance", 0, Range{1e-15, 1e6});
    e.adapt_measurement_noise = t->boolean_or("adapt_measurement_noise", true);
    e.adapt_process_noise = t->boolean_or("adapt_process_noise", false);
    e.prior_shape = t->number_or("prior_shape", 10.0, Range{0.0, 1e9});
    e.wishart_p = t->number_or("wishart_p", 1.0, Range{1e-9, 1e6});
    t->finish();
  }
  if (auto t = r.optional_table("energy_index")) {
    EnergyIndexSpec& e = c.energy;
    e.window_s = t->number_or("window_s", 0.1, Range{1e-4, 100.0, "s"});
    e.damping = t->numbers("damping", 0, Range{0.0, 1e3, "N m s/rad"});
    e.energy_min_j = t->number_or("energy_min_j", 0.0, Range{0.0, 1e6, "J"});
    e.energy_max_j = t->number("energy_max_j", Range{1e-12, 1e6, "J"});
    if (e.energy_max_j <= e.energy_min_j) {
      t->fail("energy_max_j",
              "= " + std::to_string(e.energy_max_j) +
                  " must be greater than energy_min_j = " + std::to_string(e.energy_min_j));
    }
    t->finish();
  }
  if (auto t = r.optional_table("selection")) {
    SelectionSpec& s = c.selection;
    s.enabled = t->boolean_or("enabled", true);
    s.desired_index = t->number_or("desired_index", 0.85, Range{0.0, 1.0});
    s.agents = t->strings_or("agents", {});
    s.full_weight_at_threshold = t->boolean_or("full_weight_at_threshold", false);
    t->finish();
  }
}

}  // namespace

ControllerSpec read_controller(TableReader r) {
  ControllerSpec c;
  const std::string k = r.choice("kind", {"joint_pd", "consensus_pd", "ntsm", "adaptive_ntsm"});
  c.kind = k == "joint_pd"       ? ControllerKind::kJointPd
           : k == "consensus_pd" ? ControllerKind::kConsensusPd
           : k == "ntsm"         ? ControllerKind::kNtsm
                                 : ControllerKind::kAdaptiveNtsm;
  if (c.kind == ControllerKind::kJointPd || c.kind == ControllerKind::kConsensusPd) {
    c.kp = r.numbers("kp", 0, Range{0.0, 1e6});
    c.kd = r.numbers("kd", 0, Range{0.0, 1e6});
    c.gravity_compensation = r.boolean_or("gravity_compensation", true);
    r.finish();
    return c;
  }
  const bool adaptive = c.kind == ControllerKind::kAdaptiveNtsm;
  c.task_dim = r.choice_or("task_space", adaptive ? "position" : "full_pose",
                           {"full_pose", "position"}) == "full_pose"
                   ? 7
                   : 3;
  if (adaptive && c.task_dim != 3) {
    r.fail("task_space",
           R"(= "full_pose": the adaptive NTSM of chapter 5 is translational ("position"))");
  }
  const std::string fb =
      r.choice_or("feedback", adaptive ? "mixed_inexact" : "mixed",
                  {"without_self_delay", "exact_self_delay", "mixed", "mixed_inexact"});
  c.feedback = fb == "without_self_delay" ? control::FeedbackType::kNoSelfDelay
               : fb == "exact_self_delay" ? control::FeedbackType::kExactSelfDelay
               : fb == "mixed"            ? control::FeedbackType::kMixed
                                          : control::FeedbackType::kMixedInexact;
  if (adaptive && c.feedback != control::FeedbackType::kMixedInexact) {
    r.fail("feedback",
           "= \"" + fb +
               R"(": the adaptive NTSM uses the inexact self-delay (5.3)-(5.4): "mixed_inexact")");
  }
  c.alpha_h = read_alpha(r);
  c.beta = r.number_or("beta", 1.0, Range{1e-6, 1e6});
  c.gain = read_gain(r);
  c.switching = read_switching(r);
  c.nominal_delay_s = r.number_or("nominal_delay_s", 0.0, Range{0.0, 10.0, "s"});
  if (adaptive) {
    c.theta0 = r.number_or("theta0", 0.0, Range{0.0, 1e9});
    c.theta_max = r.number_or("theta_max", 1e300, Range{0.0, 1e300});
  } else {
    c.velocity_error_bound = r.number_or("velocity_error_bound", 0.0, Range{0.0, 100.0, "m/s"});
  }
  read_estimation(r, c);
  r.finish();
  return c;
}

}  // namespace antsm::sil::detail

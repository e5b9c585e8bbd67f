#include "sil/sim/smms_simulation.hpp"

#include "firmware/control/smms/internal_wrench.hpp"
#include "firmware/control/smms/pose_error.hpp"
#include "sil/common/random.hpp"
#include "sil/scenario/toml_reader.hpp"
#include "sil/sim/period_loop.hpp"
#include "sil/sim/smms_stations.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace antsm::sil {

namespace {

const ArmSpec& arm_named(const Scenario& sc, const std::string& name) {
  return *std::find_if(sc.arms.begin(), sc.arms.end(),
                       [&](const ArmSpec& a) { return a.name == name; });
}

std::size_t capacity(const DelaySpec& d, double packet_period_s) {
  return static_cast<std::size_t>(std::ceil(d.max_delay_s() / packet_period_s)) + 8U;
}

// Window samples of a quantity, by component or by norm.
struct Samples {
  std::vector<double> values;
  void add3(const Vec3& v) { values.insert(values.end(), {v(0), v(1), v(2)}); }
  void add(double v) { values.push_back(v); }
};

// What the object applies to a slave besides its payload: minus the torque part of its share.
Vec6 torque_load(const Vec6& share) {
  Vec6 h = Vec6::Zero();
  h.tail<3>() = -share.tail<3>();
  return h;
}

// Running mean and variance of a 3-vector, per axis.
struct Moments {
  Vec3 sum = Vec3::Zero();
  Vec3 sq = Vec3::Zero();
  double n = 0.0;
  void add(const Vec3& v) {
    sum += v;
    sq += v.cwiseProduct(v);
    n += 1.0;
  }
  Vec3 mean() const { return n > 0.0 ? Vec3(sum / n) : Vec3::Zero(); }
  double pooled_sd() const {
    if (n <= 0.0) {
      return 0.0;
    }
    const Vec3 m = mean();
    return std::sqrt((sq / n - m.cwiseProduct(m)).cwiseMax(0.0).mean());
  }
};

double ratio(const Vec3& tau_abs_max, const Vec3& limit) {
  return tau_abs_max.cwiseQuotient(limit).maxCoeff();
}

}  // namespace

struct SmmsSimulation::State {
  explicit State(const Scenario& sc)
      : geometry(SmmsGeometry::from(sc)),
        master(sc, arm_named(sc, sc.smms->master), stream_seed(sc.seed, 100)),
        leader(sc, arm_named(sc, sc.smms->leader), stream_seed(sc.seed, 101), geometry),
        follower(sc, arm_named(sc, sc.smms->follower), stream_seed(sc.seed, 102), geometry),
        to_leader(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1000),
                  capacity(sc.network.delay, sc.network.packet_period_s)),
        to_master(sc.network.delay, sc.network.loss, stream_seed(sc.seed, 1001),
                  capacity(sc.network.delay, sc.network.packet_period_s)),
        to_follower(sc.smms->cooperation_delay, sc.network.loss, stream_seed(sc.seed, 1002),
                    capacity(sc.smms->cooperation_delay, sc.network.packet_period_s)),
        physical(*cs::WrenchAllocation<kSmmsSlaves>::create(geometry.allocation)),
        human(arm_named(sc, sc.smms->master).human_force),
        stiffness{sc.smms->contact_force_stiffness, sc.smms->contact_torque_stiffness} {}

  SmmsGeometry geometry;  // before the stations: they keep a reference
  SmmsMaster master;
  SmmsLeader leader;
  SmmsFollower follower;
  Channel<SmmsMasterPacket> to_leader;    // T_m0
  Channel<cs::WrenchPacket> to_master;    // T_0m
  Channel<SmmsLeaderPacket> to_follower;  // T_i0
  HoldLastReceiver<SmmsMasterPacket> at_leader;
  HoldLastReceiver<cs::WrenchPacket> at_master;
  HoldLastReceiver<SmmsLeaderPacket> at_follower;
  cs::WrenchAllocation<kSmmsSlaves> physical;  // the load sharing of the held object
  std::vector<Expression> human;
  cs::ContactStiffness stiffness;
  std::vector<double> row;  // the time-series row being recorded
  TimeNs now = 0;
  Vec6 h_h = Vec6::Zero();
  // The object as the leader holds it (7.20)-(7.21), its wrench (7.13) and the slaves' loads.
  cs::TaskMotion object{};
  cs::PerArm<Vec6, kSmmsSlaves> load = cs::filled<Vec6, kSmmsSlaves>(Vec6::Zero());
  cs::InternalWrench<kSmmsSlaves> internal{};
  double squeeze = 0.0;
  // Metrics window.
  Samples master_p;
  Samples master_o;
  Samples object_p;
  Samples object_o;
  Samples follower_p;
  Samples follower_o;
  Samples internal_f;
  Samples internal_t;
  Samples prediction;
  Moments measured;
  Moments predicted;
  Samples master_norm;
  Samples object_norm;
  Samples follower_norm;
  Vec6 sum_object = Vec6::Zero();
  Vec6 sum_leader = Vec6::Zero();
  Vec6 sum_follower = Vec6::Zero();
  Vec3 sum_additional = Vec3::Zero();
  Vec3 sum_allocated = Vec3::Zero();
  Vec3 internal_f_max = Vec3::Zero();
  Vec3 internal_t_max = Vec3::Zero();
  Vec3 printed_f_max = Vec3::Zero();
  Vec3 printed_t_max = Vec3::Zero();
  double resultant_max = 0.0;
  double squeeze_max = 0.0;
  double squeeze_initial = 0.0;
  std::size_t window = 0;
  std::array<double, 3> saturated{};
  std::array<std::uint64_t, 3> rejected{};
  std::array<Vec3, 3> tau_max{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double master_converged = 0.0;
  double object_converged = 0.0;
  double max_age_m0 = 0.0;
  double max_age_0m = 0.0;
  double max_age_i0 = 0.0;
};

SmmsSimulation::SmmsSimulation(Scenario scenario)
    : sc_(std::move(scenario)), st_(std::make_unique<State>(sc_)), table_({}, 0) {
  build_columns();
  // The window's samples are reserved here: the control periods allocate nothing.
  const auto window =
      static_cast<std::size_t>((sc_.metrics_to_s - sc_.metrics_from_s) / sc_.control_period_s) + 2;
  State& st = *st_;
  for (Samples* s :
       {&st.master_p, &st.master_o, &st.object_p, &st.object_o, &st.follower_p, &st.follower_o}) {
    s->values.reserve(3 * window);
  }
  for (Samples* s : {&st.internal_f, &st.internal_t, &st.prediction, &st.master_norm,
                     &st.object_norm, &st.follower_norm}) {
    s->values.reserve(window);
  }
  result_.agents.resize(3);
  result_.agents[0].name = sc_.smms->master;
  result_.agents[1].name = sc_.smms->leader;
  result_.agents[2].name = sc_.smms->follower;
  for (auto& a : result_.agents) {
    a.model = "omni";
  }
}

SmmsSimulation::~SmmsSimulation() = default;

void SmmsSimulation::build_columns() {
  std::vector<std::string> cols{"t"};
  const auto add = [&](const std::string& p, std::initializer_list<const char*> suffixes) {
    for (const char* s : suffixes) {
      cols.push_back(p + s);
    }
  };
  for (const char* p : {"m_", "m_r_", "m_ea_", "obj_", "obj_ea_", "l_", "f_"}) {
    add(p, {"x", "y", "z"});
  }
  for (const char* p : {"hO_", "hL_", "hF_"}) {
    add(p, {"fx", "fy", "fz", "tx", "ty", "tz"});
  }
  for (const char* p : {"tadd_", "fint_", "tint_"}) {
    add(p, {"x", "y", "z"});
  }
  for (const char* p : {"h0_", "hhat_"}) {
    add(p, {"fx", "fy", "fz"});
  }
  for (const char* p : {"m_tau", "l_tau", "f_tau"}) {
    add(p, {"1", "2", "3"});
  }
  add("", {"m_theta", "l_theta", "f_theta", "l_Bsd", "f_Bsd", "Tm0_age_ms", "T0m_age_ms",
           "Ti0_age_ms"});
  const auto rows = static_cast<std::size_t>(sc_.duration_s / sc_.record_period_s) + 2;
  table_ = CsvTable(cols, rows);
  st_->row.reserve(cols.size());
}

void SmmsSimulation::period(TimeNs now, bool send, bool record, bool in_window) {
  State& st = *st_;
  st.now = now;
  st.to_leader.deliver(now, st.at_leader);
  st.to_master.deliver(now, st.at_master);
  st.to_follower.deliver(now, st.at_follower);
  const double t = to_seconds(now);
  // The physical load: the object's wrench (7.13) at its actual motion (the pose of the
  // leader's grasp (7.20)-(7.21)), shared as allocated; the force parts act as the slaves'
  // payloads inside their integrators, the torque parts as held external torques.
  st.object =
      cs::object_motion_from_arm<kSmmsSlaves>(st.geometry.grasp, 0, st.leader.arm().true_motion());
  st.load =
      st.physical
          .allocate(cs::world_offsets<kSmmsSlaves>(st.geometry.grasp, st.object.orientation()),
                    st.geometry.object_wrench(st.object))
          .wrench;
  st.h_h << st.human[0](t), st.human[1](t), st.human[2](t), Vec3::Zero();
  st.master.control(now, st.h_h, st.at_master);
  st.leader.control(now, st.at_leader, st.load[0]);
  if (now == 0) {  // the run starts in a static hold: the follower knows the leader's grasp
    st.at_follower.accept(Packet<SmmsLeaderPacket>{0, 0, st.leader.forward()});
  }
  st.follower.control(now, st.at_follower);
  if (send) {
    st.to_leader.send(now, st.master.packet());
    st.to_master.send(now, st.leader.wrench_packet());
    st.to_follower.send(now, st.leader.forward());
  }
  const auto age = [&](const auto& rx, double& worst) {
    if (rx.has_value()) {
      worst = std::max(worst, to_seconds(rx.age(now)));
    }
  };
  age(st.at_leader, st.max_age_m0);
  age(st.at_master, st.max_age_0m);
  age(st.at_follower, st.max_age_i0);
  const std::array<const SmmsStep*, 3> steps{&st.master.last(), &st.leader.last(),
                                             &st.follower.last()};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    st.rejected[i] += steps[i]->rejected ? 1U : 0U;
    if (in_window) {
      st.saturated[i] += steps[i]->saturated ? 1.0 : 0.0;
    }
  }
  accumulate(in_window);
  if (record) {
    record_row(t);
  }
}

void SmmsSimulation::accumulate(bool in_window) {
  State& st = *st_;
  const double t = to_seconds(st.now);
  const cs::TaskMotion xm = st.master.arm().true_motion();
  const cs::TaskMotion x0 = st.leader.arm().true_motion();
  const cs::TaskMotion x1 = st.follower.arm().true_motion();
  const cs::TaskMotion& target = st.leader.object_target();
  const cs::TaskMotion g0 = cs::grasp_motion<kSmmsSlaves>(st.geometry.grasp, 0, target);
  const cs::TaskMotion g1 = cs::grasp_motion<kSmmsSlaves>(st.geometry.grasp, 1, target);
  st.internal = cs::internal_wrench<kSmmsSlaves>(st.stiffness, {x0.pose, x1.pose},
                                                 {g0.pose, g1.pose});  // (7.37)
  const Mat3 r = math::rotation_matrix<double>(st.object.orientation());
  st.squeeze = ((x1.position() - x0.position()) -
                r * (st.geometry.grasp.offset(1) - st.geometry.grasp.offset(0)))
                   .norm();
  if (st.now == 0) {
    st.squeeze_initial = st.squeeze;
  }
  const Vec6 em = cs::pose_error(xm.pose, st.master.reference().pose);
  const Vec6 eo = cs::pose_error(st.object.pose, target.pose);
  const Vec6 ef = cs::pose_error(x1.pose, g1.pose);
  if (em.head<3>().norm() > 1e-3) {
    st.master_converged = t;
  }
  if (eo.head<3>().norm() > 5e-3) {
    st.object_converged = t;
  }
  if (!in_window) {
    return;
  }
  ++st.window;
  st.master_p.add3(em.head<3>());
  st.master_o.add3(em.tail<3>());
  st.object_p.add3(eo.head<3>());
  st.object_o.add3(eo.tail<3>());
  st.follower_p.add3(ef.head<3>());
  st.follower_o.add3(ef.tail<3>());
  st.master_norm.add(em.head<3>().norm());
  st.object_norm.add(eo.head<3>().norm());
  st.follower_norm.add(ef.head<3>().norm());
  const Vec6& h_int = st.internal.wrench[0];
  st.internal_f.add(h_int.head<3>().norm());
  st.internal_t.add(h_int.tail<3>().norm());
  st.internal_f_max = st.internal_f_max.cwiseMax(st.internal.magnitude.head<3>());
  st.internal_t_max = st.internal_t_max.cwiseMax(st.internal.magnitude.tail<3>());
  st.printed_f_max = st.printed_f_max.cwiseMax(st.internal.printed.head<3>());
  st.printed_t_max = st.printed_t_max.cwiseMax(st.internal.printed.tail<3>());
  st.squeeze_max = std::max(st.squeeze_max, st.squeeze);
  const cs::AllocationOutput<kSmmsSlaves>& a = st.leader.allocation();
  st.sum_object += st.leader.object_wrench();
  st.sum_leader += a.wrench[0];
  st.sum_follower += a.wrench[1];
  st.sum_additional += a.additional_torque;
  st.sum_allocated += a.wrench[0].tail<3>() + a.wrench[1].tail<3>();
  st.resultant_max = std::max(st.resultant_max, (a.resultant - st.leader.object_wrench()).norm());
  if (st.master.prediction_valid()) {
    st.prediction.add((st.master.prediction().head<3>() - st.load[0].head<3>()).norm());
    st.measured.add(Vec3(st.load[0].head<3>()));
    st.predicted.add(Vec3(st.master.prediction().head<3>()));
  }
}

void SmmsSimulation::record_row(double t) {
  State& st = *st_;
  std::vector<double>& row = st.row;  // reserved once: recording allocates nothing
  row.clear();
  const auto put = [&](const auto& v) {
    for (int k = 0; k < v.size(); ++k) {
      row.push_back(v(k));
    }
  };
  row.push_back(t);
  const cs::TaskMotion xm = st.master.arm().true_motion();
  put(xm.position());
  put(st.master.reference().position());
  put(Vec3(cs::pose_error(xm.pose, st.master.reference().pose).tail<3>()));
  put(st.object.position());
  put(Vec3(cs::pose_error(st.object.pose, st.leader.object_target().pose).tail<3>()));
  put(st.leader.arm().true_motion().position());
  put(st.follower.arm().true_motion().position());
  const cs::AllocationOutput<kSmmsSlaves>& a = st.leader.allocation();
  put(st.leader.object_wrench());
  put(a.wrench[0]);
  put(a.wrench[1]);
  put(a.additional_torque);
  put(Vec3(st.internal.wrench[0].head<3>()));
  put(Vec3(st.internal.wrench[0].tail<3>()));
  put(Vec3(st.load[0].head<3>()));
  put(Vec3(st.master.prediction().head<3>()));
  for (const SmmsStep* s : {&st.master.last(), &st.leader.last(), &st.follower.last()}) {
    put(s->tau);
  }
  row.insert(row.end(),
             {st.master.last().theta_hat, st.leader.last().theta_hat, st.follower.last().theta_hat,
              st.leader.last().self_delay_bound, st.follower.last().self_delay_bound});
  const auto age_ms = [&](const auto& rx) {
    return rx.has_value() ? 1e3 * to_seconds(rx.age(st.now)) : 0.0;
  };
  row.insert(row.end(), {age_ms(st.at_leader), age_ms(st.at_master), age_ms(st.at_follower)});
  table_.append(row);
}

void SmmsSimulation::run(const std::function<void(double)>& progress) {
  State& st = *st_;
  const double dt = sc_.control_period_s;
  run_periods(
      sc_, progress, result_,
      [this](const PeriodTick& p) { period(p.now, p.send, p.record, p.in_window); },
      [&](const PeriodTick& p) {
        const std::array<bool, 3> ok{
            st.master.arm().advance(p.t_s, dt, st.master.last().tau, st.h_h),
            st.leader.arm().advance(p.t_s, dt, st.leader.last().tau, torque_load(st.load[0])),
            st.follower.arm().advance(p.t_s, dt, st.follower.last().tau, torque_load(st.load[1]))};
        const std::array<const SmmsArm*, 3> arms{&st.master.arm(), &st.leader.arm(),
                                                 &st.follower.arm()};
        for (std::size_t i = 0; i < 3; ++i) {
          result_.agents[i].diverged = result_.agents[i].diverged || !ok[i];
          st.tau_max[i] = st.tau_max[i].cwiseMax(arms[i]->applied_torque().cwiseAbs());
        }
      });
  finish();
  if (progress) {
    progress(1.0);
  }
}

void SmmsSimulation::finish() {
  State& st = *st_;
  SmmsResult s;
  s.master = sc_.smms->master;
  s.leader = sc_.smms->leader;
  s.follower = sc_.smms->follower;
  const double w = std::max<double>(1.0, static_cast<double>(st.window));
  s.object_wrench_mean = st.sum_object / w;
  s.leader_wrench_mean = st.sum_leader / w;
  s.follower_wrench_mean = st.sum_follower / w;
  s.displacement = st.leader.allocation().displacement;
  s.additional_torque_mean = st.sum_additional / w;
  s.allocated_torque_mean = st.sum_allocated / w;
  s.resultant_error_max = st.resultant_max;
  s.internal_force_max = st.internal_f_max;
  s.internal_torque_max = st.internal_t_max;
  s.internal_force = box_stats(st.internal_f.values);
  s.internal_torque = box_stats(st.internal_t.values);
  s.printed_force_max = st.printed_f_max;
  s.printed_torque_max = st.printed_t_max;
  s.squeeze_max = st.squeeze_max;
  s.squeeze_initial = st.squeeze_initial;
  s.master_position_error = box_stats(st.master_p.values);
  s.master_orientation_error = box_stats(st.master_o.values);
  s.object_position_error = box_stats(st.object_p.values);
  s.object_orientation_error = box_stats(st.object_o.values);
  s.follower_position_error = box_stats(st.follower_p.values);
  s.follower_orientation_error = box_stats(st.follower_o.values);
  s.master_convergence_s = st.master_converged;
  s.object_convergence_s = st.object_converged;
  s.force_prediction_error = box_stats(st.prediction.values);
  s.measured_force_mean = st.measured.mean();
  s.predicted_force_mean = st.predicted.mean();
  s.measured_force_sd = st.measured.pooled_sd();
  s.predicted_force_sd = st.predicted.pooled_sd();
  s.leader_wrench_final = st.load[0];
  s.predicted_wrench_final = st.master.prediction();
  const std::array<const SmmsArm*, 3> arms{&st.master.arm(), &st.leader.arm(), &st.follower.arm()};
  s.master_torque_ratio = ratio(st.tau_max[0], arms[0]->torque_max());
  s.leader_torque_ratio = ratio(st.tau_max[1], arms[1]->torque_max());
  s.follower_torque_ratio = ratio(st.tau_max[2], arms[2]->torque_max());
  s.slave_torque_limit = st.geometry.slave_torque_max;
  const std::array<const Samples*, 3> norms{&st.master_norm, &st.object_norm, &st.follower_norm};
  for (std::size_t i = 0; i < 3; ++i) {
    AgentResult& a = result_.agents[i];
    a.error = box_stats(norms[i]->values);
    a.final_error = norms[i]->values.empty() ? 0.0 : norms[i]->values.back();
    a.max_abs_torque = st.tau_max[i];
    a.saturated_fraction = st.saturated[i] / w;
    a.rejected_steps = st.rejected[i];
  }
  result_.agents[0].convergence_s = st.master_converged;
  result_.agents[1].convergence_s = st.object_converged;
  const auto link = [](const std::string& from, const std::string& to, const ChannelStats& stats,
                       std::uint64_t stale, double age) {
    LinkResult l;
    l.from = from;
    l.to = to;
    l.weight = 1.0;
    l.stats = stats;
    l.stale = stale;
    l.max_age_s = age;
    return l;
  };
  result_.links = {
      link(s.master, s.leader, st.to_leader.stats(), st.at_leader.stale(), st.max_age_m0),
      link(s.leader, s.master, st.to_master.stats(), st.at_master.stale(), st.max_age_0m),
      link(s.leader, s.follower, st.to_follower.stats(), st.at_follower.stale(), st.max_age_i0)};
  result_.pooled_error = result_.agents[1].error;
  result_.smms = s;
}

}  // namespace antsm::sil

// Explicit instantiations of the chapter-7 single-master-multiple-slave units for the Phantom
// Omni (master, leader and followers) at double precision and two grasping arms (the §7.3
// set-up), so the firmware library holds their object code and the no-heap link check sees
// every function the arm controllers can call.
#include "firmware/control/smms/base_frame.hpp"
#include "firmware/control/smms/cooperative_ntsm.hpp"
#include "firmware/control/smms/grasp.hpp"
#include "firmware/control/smms/internal_wrench.hpp"
#include "firmware/control/smms/joint_impedance.hpp"
#include "firmware/control/smms/leader_ntsm.hpp"
#include "firmware/control/smms/master_ntsm.hpp"
#include "firmware/control/smms/object_dynamics.hpp"
#include "firmware/control/smms/pose_error.hpp"
#include "firmware/control/smms/pose_law.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/control/smms/wrench_allocation.hpp"
#include "firmware/control/smms/wrench_estimation.hpp"
#include "firmware/model/phantom_omni.hpp"

namespace antsm::control::teleop {

template class ForceEstimator<6>;
template class ForcePredictor<6>;

}  // namespace antsm::control::teleop

namespace antsm::control::smms {

template struct GraspGeometry<2>;
template PerArm<Vec3, 2> world_offsets<2>(const GraspGeometry<2>&, const Quatd&);
template Mat<double, 6, 12> grasp_matrix<2>(const PerArm<Vec3, 2>&);
template TaskMotion grasp_motion<2>(const GraspGeometry<2>&, int, const TaskMotion&);
template TaskMotion object_motion_from_arm<2>(const GraspGeometry<2>&, int, const TaskMotion&);
template TaskMotion neighbour_motion<2>(const GraspGeometry<2>&, int, int, const TaskMotion&);
template class WrenchAllocation<2>;
template AllocationInternalWrench<2> allocation_internal_wrench<2>(const PerArm<double, 2>&,
                                                                   const PerArm<Vec3, 2>&,
                                                                   const Vec<double, 12>&);
template InternalWrench<2> internal_wrench<2>(const ContactStiffness&, const PerArm<Vec7, 2>&,
                                              const PerArm<Vec7, 2>&);
template class JointImpedance<model::PhantomOmni>;
template class MasterNtsm<model::PhantomOmni>;
template class CooperativeNtsm<model::PhantomOmni>;
template class LeaderNtsm<model::PhantomOmni>;
template PoseJacobian<3> pose_jacobian<model::PhantomOmni>(const model::PhantomOmni&, const Vec3&,
                                                           const Vec3&);

}  // namespace antsm::control::smms

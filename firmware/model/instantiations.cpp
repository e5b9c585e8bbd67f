// Explicit instantiations of the model templates for the two arms of the thesis, so the
// firmware library holds the code the arm controller runs (see math/instantiations.cpp).
#include "firmware/control/adaptive_ntsm.hpp"
#include "firmware/control/consensus_pd.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/model/analytic_jacobian.hpp"
#include "firmware/model/dh.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/task_space_dynamics.hpp"
#include "firmware/model/two_link_planar.hpp"

namespace antsm::model {

template Pose fk_quaternion<3>(const DhTable<3>&, const Vec<double, 3>&);
template Pose fk_quaternion<2>(const DhTable<2>&, const Vec<double, 2>&);
template Pose fk_homogeneous<3>(const DhTable<3>&, const Vec<double, 3>&);
template Mat<double, 6, 3> dh_geometric_jacobian<3>(const DhTable<3>&, const Vec<double, 3>&);
template Mat<double, 6, 2> dh_geometric_jacobian<2>(const DhTable<2>&, const Vec<double, 2>&);
template Mat<double, 7, 3> analytic_jacobian<3>(const Mat<double, 6, 3>&, const Quatd&);
template Mat<double, 7, 2> analytic_jacobian<2>(const Mat<double, 6, 2>&, const Quatd&);

template bool forward_dynamics<PhantomOmni>(const PhantomOmni&, const Vec3&, const Vec3&,
                                            const Vec3&, Vec3&);
template bool forward_dynamics<TwoLinkPlanar>(const TwoLinkPlanar&, const Vec<double, 2>&,
                                              const Vec<double, 2>&, const Vec<double, 2>&,
                                              Vec<double, 2>&);
template bool forward_dynamics<ScaledArm<PhantomOmni>>(const ScaledArm<PhantomOmni>&, const Vec3&,
                                                       const Vec3&, const Vec3&, Vec3&);
template bool forward_dynamics<ScaledArm<TwoLinkPlanar>>(const ScaledArm<TwoLinkPlanar>&,
                                                         const Vec<double, 2>&,
                                                         const Vec<double, 2>&,
                                                         const Vec<double, 2>&, Vec<double, 2>&);
template class ScaledArm<PhantomOmni>;
template class ScaledArm<TwoLinkPlanar>;

template TaskSpaceDynamics<3, 3> task_space_dynamics<3, 3>(const Mat3&, const Mat3&, const Vec3&,
                                                           const Mat3&, const Mat3&, double);
template TaskSpaceDynamics<3, 2> task_space_dynamics<3, 2>(const Mat<double, 2, 2>&,
                                                           const Mat<double, 2, 2>&,
                                                           const Vec<double, 2>&,
                                                           const Mat<double, 3, 2>&,
                                                           const Mat<double, 3, 2>&, double);
template TaskSpaceDynamics<7, 3> task_space_dynamics<7, 3>(const Mat3&, const Mat3&, const Vec3&,
                                                           const Mat<double, 7, 3>&,
                                                           const Mat<double, 7, 3>&, double);

}  // namespace antsm::model

namespace antsm::control {
template class JointPd<model::PhantomOmni>;
template class JointPd<model::TwoLinkPlanar>;
template class ConsensusPd<model::PhantomOmni>;
template class ConsensusPd<model::TwoLinkPlanar>;
template class Ntsm<model::PhantomOmni, 7>;
template class Ntsm<model::PhantomOmni, 3>;
template class Ntsm<model::TwoLinkPlanar, 7>;
template class Ntsm<model::TwoLinkPlanar, 3>;
template class AdaptiveNtsm<model::PhantomOmni, 3>;
template class AdaptiveNtsm<model::TwoLinkPlanar, 3>;
}  // namespace antsm::control

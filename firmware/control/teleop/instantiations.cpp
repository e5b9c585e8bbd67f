// Explicit instantiations of the chapter-6 bilateral teleoperation units for the Phantom Omni
// (master and slave) at double precision, so the firmware library holds their object code and
// the no-heap link check sees every function the arm controller can call.
#include "firmware/control/teleop/environment_model.hpp"
#include "firmware/control/teleop/force_estimator.hpp"
#include "firmware/control/teleop/force_predictor.hpp"
#include "firmware/control/teleop/impedance_reference.hpp"
#include "firmware/control/teleop/master_adaptive_ntsm.hpp"
#include "firmware/control/teleop/ntsm_no_self_delay.hpp"
#include "firmware/control/teleop/p_like.hpp"
#include "firmware/control/teleop/slave_adaptive_ntsm.hpp"
#include "firmware/control/teleop/slave_input.hpp"
#include "firmware/control/teleop/slave_law.hpp"
#include "firmware/control/teleop/sliding_law.hpp"
#include "firmware/control/teleop/teleop_condition.hpp"
#include "firmware/model/phantom_omni.hpp"

namespace antsm::control::teleop {

template AxisRegressor<3> axis_regressor<3>(const Vec3&, const Vec3&);
template Vec3 axis_force<3>(const AxisParameters<3>&, const AxisRegressor<3>&);
template class ForceEstimator<3>;
template class ForcePredictor<3>;
template class ImpedanceReference<3>;
template class MasterAdaptiveNtsm<model::PhantomOmni>;
template class SlaveAdaptiveNtsm<model::PhantomOmni>;
template class NtsmNoSelfDelay<model::PhantomOmni>;
template class PLike<model::PhantomOmni>;
template bool finite_slave_input<3>(const SlaveInput<3>&);

}  // namespace antsm::control::teleop

// Explicit instantiations of the estimators for the two arms of the thesis, so the firmware
// library holds the code the arm controller runs (see math/instantiations.cpp).
#include "firmware/control/neighbour_selection.hpp"
#include "firmware/estimation/energy_index.hpp"
#include "firmware/estimation/joint_state_estimator.hpp"
#include "firmware/model/phantom_omni.hpp"
#include "firmware/model/two_link_planar.hpp"

namespace antsm::estimation {
template class CdUkf<6, 3>;
template class CdUkf<4, 2>;
template class JointStateEstimator<model::PhantomOmni>;
template class JointStateEstimator<model::TwoLinkPlanar>;
template class InverseWishartEstimator<3>;
template class InverseWishartEstimator<6>;
template class EnergyIndex<3>;
template class EnergyIndex<2>;
}  // namespace antsm::estimation

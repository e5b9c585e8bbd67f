// Explicit instantiations of the math templates at the precisions the targets use (double
// on the arm controller, float on the joint boards), so the firmware library holds their
// object code: the no-heap link check then sees every function the targets can call.
#include "firmware/math/cholesky.hpp"
#include "firmware/math/delay_line.hpp"
#include "firmware/math/filtered_differentiator.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/math/low_pass_filter.hpp"
#include "firmware/math/ntsm_power.hpp"
#include "firmware/math/pseudo_inverse.hpp"
#include "firmware/math/quaternion.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/math/sign.hpp"
#include "firmware/math/symmetric_eigen.hpp"

namespace antsm::math {

template class Cholesky<2>;
template class Cholesky<3>;
template class Cholesky<6>;
template class Ldlt<2>;
template class Ldlt<3>;
template SymmetricEigenvalues<3> symmetric_eigenvalues<3>(const Mat<double, 3, 3>&);
template SymmetricEigenvalues<6> symmetric_eigenvalues<6>(const Mat<double, 6, 6>&);
template class LowPassFilter<double, 3>;
template class LowPassFilter<float, 3>;
template class FilteredDifferentiator<double, 3>;
template class FilteredDifferentiator<double, 2>;
template class FilteredDifferentiator<float, 3>;
template class DelayLine<Vec7, 512>;
template class DelayLine<Vec3, 512>;

template Quat<double> quat_product<double>(const Quat<double>&, const Quat<double>&);
template Quat<float> quat_product<float>(const Quat<float>&, const Quat<float>&);
template Quat<double> quaternion_error<double>(const Quat<double>&, const Quat<double>&);
template Quat<double> quaternion_error_rate<double>(const Quat<double>&, const Vec<double, 3>&,
                                                    const Vec<double, 3>&);
template Vec<double, 3> angular_velocity<double>(const Quat<double>&, const Quat<double>&);
template Mat<double, 3, 3> rotation_matrix<double>(const Quat<double>&);
template Quat<double> quat_from_rotation<double>(const Mat<double, 3, 3>&);
template Quat<float> quat_from_rotation<float>(const Mat<float, 3, 3>&);
template bool normalize<double>(Quat<double>&);

template Vec<double, 7> NtsmExponent::pow_alpha<double, 7>(const Vec<double, 7>&) const;
template Vec<double, 7> NtsmExponent::pow_two_minus_alpha<double, 7>(const Vec<double, 7>&) const;
template Vec<double, 7> NtsmExponent::pow_alpha_minus_one<double, 7>(const Vec<double, 7>&) const;
template Vec<double, 7> NtsmExponent::pow_one_minus_alpha<double, 7>(const Vec<double, 7>&) const;
template Vec<double, 3> NtsmExponent::pow_alpha<double, 3>(const Vec<double, 3>&) const;
template Vec<float, 3> NtsmExponent::pow_alpha<float, 3>(const Vec<float, 3>&) const;

template Vec<double, 7> saturation<double, 7>(const Vec<double, 7>&, double);
template Vec<double, 3> saturation<double, 3>(const Vec<double, 3>&, double);
template Vec<double, 7> boundary_layer<double, 7>(const Vec<double, 7>&, double);

template PseudoInverse<3, 3> pseudo_inverse<3, 3>(const Mat<double, 3, 3>&, double);
template PseudoInverse<3, 2> pseudo_inverse<3, 2>(const Mat<double, 3, 2>&, double);
template PseudoInverse<7, 3> pseudo_inverse<7, 3>(const Mat<double, 7, 3>&, double);
template PseudoInverse<7, 2> pseudo_inverse<7, 2>(const Mat<double, 7, 2>&, double);
template PseudoInverse<2, 3> pseudo_inverse<2, 3>(const Mat<double, 2, 3>&, double);

}  // namespace antsm::math

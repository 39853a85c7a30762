// cable_problem's compiled instances for the other element types (AANCF_OTHER_CABLE_MEASURES in
// cable_problem.hpp), spatial: compiled once here instead of in every test and program that uses them.
#include <aancf/assembly/cable_problem.hpp>

namespace aancf {
#define AANCF_CABLE_PROBLEM_INSTANCE(Axial, Curvature) \
    template class cable_problem<ancf_cable_element<double, Axial, Curvature, 3>>;
AANCF_OTHER_CABLE_MEASURES(AANCF_CABLE_PROBLEM_INSTANCE)
}  // namespace aancf

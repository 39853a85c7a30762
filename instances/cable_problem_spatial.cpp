// cable_problem's compiled instances, spatial: the default element, and with AANCF_COMPILED_INSTANCES = 2 the
// programs' other strain measures (AANCF_DEFAULT_CABLE_MEASURES and AANCF_OTHER_CABLE_MEASURES in
// cable_problem.hpp). Compiled once here instead of in every test and program that uses them; one file per
// dimension, so that the two compile side by side.
#include <aancf/assembly/cable_problem.hpp>

namespace aancf {
#define AANCF_CABLE_PROBLEM_INSTANCE(Axial, Curvature) \
    template class cable_problem<ancf_cable_element<double, Axial, Curvature, 3>>;
AANCF_DEFAULT_CABLE_MEASURES(AANCF_CABLE_PROBLEM_INSTANCE)
#if AANCF_COMPILED_INSTANCES >= 2
AANCF_OTHER_CABLE_MEASURES(AANCF_CABLE_PROBLEM_INSTANCE)
#endif
}  // namespace aancf

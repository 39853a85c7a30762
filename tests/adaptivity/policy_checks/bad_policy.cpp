// Compiled by ctest with -fsyntax-only and one of -DBAD_ESTIMATOR, -DBAD_MARKER, -DBAD_MERGE_RULE,
// -DBAD_POLICY_STATE (a stateful estimator that can save its state but not load it, policy_state.hpp): each
// plugs a type that does not meet a policy's requirements into the adaptive driver, and the compiler must
// stop with the library's readable message (expect_compile_error.cmake checks it). -DBAD_PROBLEM gives the
// stepper a type that is not a DAE problem (integrator/dae_problem.hpp); -DBAD_LINE_LOAD and -DBAD_POINT_LOAD add
// to a cable a load whose force has the wrong signature (loads/line_load.hpp, loads/point_load.hpp). Without any of
// these macros the file compiles (the test's control case), so a failure is the policy check's, not a typo's.
#include <aancf/adaptivity/adaptive_driver.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>

namespace {
struct no_indicators {  // an estimator that forgot indicators()
    template <class P>
    void indicator(const aancf::adaptation_context<P>&, std::vector<double>&) {}
};
struct no_propose {};  // a marker without propose()
struct saves_only {    // an estimator with save_state() but no load_state()
    template <class P>
    void indicators(const aancf::adaptation_context<P>& ctx, std::vector<double>& eta) {
        eta.assign(ctx.element_count(), 0.0);
    }
    void save_state(aancf::state_writer& out) const { out.write_double(0); }
};
struct merge_by_jumps_only {  // a merge rule that takes the old argument
    bool allows(const aancf::merge_jumps<double>&) const { return true; }
};
struct force_without_output {  // a line load whose force() returns the force instead of filling it
    aancf::line_force<double, 2> force(const aancf::cable_point<double, 2>&) const { return {}; }
};
struct force_without_time {  // a point load whose nodal_force() misses the time argument
    std::size_t node_id = 0;
    void nodal_force(const aancf::nodal_state<double, 2>&, aancf::nodal_state<double, 2>&) const {}
};
struct mass_matrix_only : aancf::cable_problem<> {  // a problem without M v products (mass_times)
    using aancf::cable_problem<>::cable_problem;
    void mass_times(const Eigen::VectorXd&) const {}
};
}  // namespace

int main() {
    using problem_type = aancf::cable_problem<>;
    problem_type cable(aancf::line_mesh<double>(1.0, 2), aancf::cable_properties<double>::circular(2e9, 7800, 0.01));
    Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0}), zero = Eigen::VectorXd::Zero(q.size());
    const aancf::adaptation_context<problem_type> ctx{0.0, 0.0, 1, cable, q, zero, zero};
#if defined(BAD_PROBLEM)
    const mass_matrix_only not_a_dae_problem(aancf::line_mesh<double>(1.0, 2),
                                             aancf::cable_properties<double>::circular(2e9, 7800, 0.01));
    aancf::hht_index3<> stepper;
    aancf::dynamic_state<double> state{0, q, zero, zero, Eigen::VectorXd()};
    stepper.initialize(not_a_dae_problem, state);
#endif
#if defined(BAD_LINE_LOAD)
    cable.add_line_load(force_without_output{});
#elif defined(BAD_POINT_LOAD)
    cable.add_point_load(force_without_time{});
#endif
#if defined(BAD_ESTIMATOR)
    aancf::adaptive_driver driver(no_indicators{}, aancf::threshold_marker(0.6, 0.25));
#elif defined(BAD_MARKER)
    aancf::adaptive_driver driver(aancf::bending_angle_estimator{}, no_propose{});
#elif defined(BAD_POLICY_STATE)
    aancf::adaptive_driver driver(saves_only{}, aancf::threshold_marker(0.6, 0.25));
#elif defined(BAD_MERGE_RULE)
    aancf::adaptive_driver driver(aancf::bending_angle_estimator{}, aancf::threshold_marker(0.6, 0.25),
                                  merge_by_jumps_only{});
#else
    aancf::adaptive_driver driver(aancf::bending_angle_estimator{}, aancf::threshold_marker(0.6, 0.25));
#endif
    return static_cast<int>(driver.mark(ctx).divide.size());
}

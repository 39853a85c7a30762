#pragma once
/// @file run_loop.hpp
/// The run loop of the programs, compiled once for every element type in the static library
/// aancf_program_runs (run_loop_elements.cpp, run_loop_spatial_elements.cpp) and shared by all programs: a program's
/// own code only turns
/// its model into a model_interface (the two functions that depend on the element type).
///
///     aancf_program::model_interface<Element> model{"falling_cable", make_problem, initial_state};
///     aancf_program::run_summary s = aancf_program::run_with<Element>(model, parameters, folder, report);
#include <nlohmann/json.hpp>

#include <aancf/assembly/cable_problem.hpp>
#include <aancf/element/ancf_cable.hpp>
#include <aancf/integrator/hht_index3.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "program_options.hpp"
#include "run_folder.hpp"

namespace aancf_program {

/// Result of one run.
struct run_summary {
    std::string status;     ///< completed | failed | interrupted | unhealthy
    int exit_status = 0;    ///< as in the file comment
    std::string error;      ///< why it did not complete
    double final_time = 0;  ///< [s]
    double wall_time = 0;   ///< [s] of the integration alone
    aancf::hht_counters counters;
    double tip_x = 0, tip_y = 0, tip_z = 0;  ///< [m] the tip at the end (tip_z = 0 in the plane)
    std::size_t final_elements = 0;
    nlohmann::json report;     ///< the final run.json (a program that writes more after the run may amend it)
    bool wrote_output = true;  ///< false: the folder could not be made or is another run's; nothing written
};

/// What the run loop needs of a model, for one element type: its name, the cable with its supports on the
/// initial mesh, and the initial state; optionally a receiver of the final problem and state (called once at
/// the end of the run, whatever its status) and one of every output time's. A program that cannot restart a run (no --restart) sets
/// restartable = false: a signal then writes no checkpoint.
template <class Element>
struct model_interface {
    using problem_type = aancf::cable_problem<Element>;
    std::string name;
    std::function<problem_type(const program_parameters&)> make_problem;
    std::function<aancf::dynamic_state<double>(const problem_type&, const program_parameters&)> initial_state;
    std::function<void(const problem_type&, const aancf::dynamic_state<double>&)> final_state = {};
    /// Optionally called at every output time (history.csv's), after the shared files' rows, with the problem
    /// and the state: for a program's own files (aancf-run's reactions, sensors and envelope).
    std::function<void(const problem_type&, const aancf::dynamic_state<double>&)> at_output = {};
    /// Optionally more columns of history.csv (aancf-run's contact_length and touchdown_s): their names
    /// (",a,b") and a writer of their cells (row_file::cells) at each output time.
    std::string history_columns;
    std::function<void(const problem_type&, const aancf::dynamic_state<double>&, row_file&)> history_cells = {};
    bool restartable = true;
};

/// Whether the cable's iteration matrix is far from symmetric: a load whose tangent is not symmetric (a contact's
/// friction or resistance, the water's drag, a follower force, the winch's transport terms: has_follower_loads()),
/// the objective Kelvin-Voigt bending damping in space (THEORY.md section 7.2), or, with the error-controlled step
/// (`step_controlled`), any Kelvin-Voigt damping: its tangent X g (g + C H e_dot)^T is not symmetric, and the skew
/// part that the symmetric kernel drops grows as beta h^2 against the mass (THEORY.md section 3.5); at the controller's
/// long steps it outweighs the transverse inertia of short elements, and Newton with the symmetric part converged
/// only linearly (the paper's benchmark at --preset recommended --tolerance 1e-3, steps of 2-10 ms: a fresh matrix's
/// second correction as large as its first). Then the run steps with the chain solver's non-symmetric variant
/// (Newton with the whole tangent converges as with the sparse LU: a slipping sheave 8.7x faster, the in-plane
/// spatial cable without rejected steps; bench/obstacle_cost, docs/RESULTS.md), else with the symmetric one (4 %
/// faster on the paper's benchmark at its fixed step, 10 % on 1e4 elements).
template <class Problem>
bool needs_nonsymmetric_solver(const Problem& problem, bool step_controlled) {
    if (problem.has_follower_loads()) return true;
    const auto& c = problem.properties();
    if (step_controlled && (c.damping_axial > 0 || c.damping_bending > 0)) return true;
    return Problem::dim == 3 && c.bending_damping_form == aancf::damping_form::objective && c.damping_bending > 0;
}

/// Runs the model into `folder` (report: the run.json written at the start) on the mesh the options
/// select; never throws for a failed run: the summary says what happened, and run.json too (a run that
/// fails while it starts up included). Defined in run_loop_impl.hpp,
/// instantiated for the element types of with_element_type() in run_loop_elements.cpp (planar) and
/// run_loop_spatial_elements.cpp (spatial).
template <class Element>
run_summary run_with(const model_interface<Element>& model, const program_parameters& p, const run_folder& folder,
                     nlohmann::json report);

/// A run that its caller steps instead of run_with's loop (the Python package's Simulation, through aancf-run's
/// scenario_simulation.hpp): run_with's cable, stepper, chain solver and mesh hook (run_loop_impl.hpp's cable_run,
/// whose change_mesh() both call after every step). It writes nothing: the caller reads the state.
template <class Element>
class stepped_run {
public:
    using problem_type = aancf::cable_problem<Element>;
    static constexpr int dim = problem_type::dim;
    virtual ~stepped_run() = default;
    /// Integrates to time t [s] in steps of the parameters' dt (or the error-controlled step's), the mesh hook and a
    /// winch's mesh changes after each; the last step ends on t exactly. Throws aancf::step_failure where a step
    /// cannot be completed.
    virtual void advance_to(double t) = 0;
    virtual const problem_type& problem() const = 0;
    virtual const aancf::dynamic_state<double>& state() const = 0;
    virtual aancf::hht_counters counters() const = 0;
    virtual Eigen::Matrix<double, dim, 1> tip() const = 0;  ///< [m] the last node of the initial mesh
};

/// The model's run as a stepped_run, at its initial state on its initial mesh (adapted by the mesh hook's
/// prepare() where the mesh is adaptive). Throws what the model's make_problem and initial_state throw. Defined in
/// run_loop_impl.hpp, instantiated with run_with.
template <class Element>
std::unique_ptr<stepped_run<Element>> make_stepped_run(const model_interface<Element>& model,
                                                       const program_parameters& p);

/// The element types a program can run (--axial-strain, --curvature, --dim): one instantiation of run_with
/// each, the planar ones in run_loop_elements.cpp, the spatial ones in run_loop_spatial_elements.cpp.
template <class AxialStrain, class Curvature, int Dim>
using program_element = aancf::ancf_cable_element<double, AxialStrain, Curvature, Dim>;
template <int Dim>
struct program_elements {
    using green_geometric = program_element<aancf::green_lagrange_strain, aancf::geometric_curvature, Dim>;
    using green_material = program_element<aancf::green_lagrange_strain, aancf::material_curvature, Dim>;
    using engineering_geometric = program_element<aancf::engineering_strain, aancf::geometric_curvature, Dim>;
    using engineering_material = program_element<aancf::engineering_strain, aancf::material_curvature, Dim>;
};
using element_green_geometric = program_elements<2>::green_geometric;
using element_green_material = program_elements<2>::green_material;
using element_engineering_geometric = program_elements<2>::engineering_geometric;
using element_engineering_material = program_elements<2>::engineering_material;

/// X(Element) for each element type of program_elements<DIM> that this build's programs run (all four, or the
/// default one with -DAANCF_PROGRAM_ELEMENTS=default): for the explicit instantiations of what with_element_type
/// dispatches to (run_loop_impl.hpp, aancf-run's scenario_runner.cpp).
#ifdef AANCF_PROGRAM_DEFAULT_ELEMENT_ONLY
#define AANCF_FOR_PROGRAM_ELEMENTS(X, DIM) X(::aancf_program::program_elements<DIM>::green_geometric)
#else
#define AANCF_FOR_PROGRAM_ELEMENTS(X, DIM)                           \
    X(::aancf_program::program_elements<DIM>::green_geometric)       \
    X(::aancf_program::program_elements<DIM>::green_material)        \
    X(::aancf_program::program_elements<DIM>::engineering_geometric) \
    X(::aancf_program::program_elements<DIM>::engineering_material)
#endif

/// Calls f(element_tag<Element>{}) with the element type of the strain measures and the dimension the options
/// name; the spatial types only for a program that runs them (Spatial: a model with `spatial = true`).
template <class Element>
struct element_tag {
    using type = Element;
};
template <int Dim, class F>
decltype(auto) with_element_type_in(const cable_options& c, F&& f) {
    using types = program_elements<Dim>;
    const bool green = c.axial_strain == "green", geometric = c.curvature == "geometric";
#ifdef AANCF_PROGRAM_DEFAULT_ELEMENT_ONLY  // -DAANCF_PROGRAM_ELEMENTS=default (program_parameters::validate says so)
    if (!(green && geometric))
        throw std::invalid_argument("this build of the programs runs only --axial-strain green --curvature geometric");
    return f(element_tag<typename types::green_geometric>{});
#else
    if (green && geometric) return f(element_tag<typename types::green_geometric>{});
    if (green) return f(element_tag<typename types::green_material>{});
    if (geometric) return f(element_tag<typename types::engineering_geometric>{});
    return f(element_tag<typename types::engineering_material>{});
#endif
}
template <bool Spatial = false, class F>
decltype(auto) with_element_type(const cable_options& c, F&& f) {
    if constexpr (Spatial) {
        if (c.dim == 3) return with_element_type_in<3>(c, std::forward<F>(f));
    } else if (c.dim != 2) {
        throw std::invalid_argument("--dim " + std::to_string(c.dim) + ": this program is planar");
    }
    return with_element_type_in<2>(c, std::forward<F>(f));
}

}  // namespace aancf_program

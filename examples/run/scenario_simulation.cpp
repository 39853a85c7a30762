/// scenario_simulation.hpp's implementation: aancf-run's cable_run (run_loop_impl.hpp) for each element type.
#include "scenario_simulation.hpp"

#include <aancf/analysis/static_solver.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include <optional>
#include <stdexcept>
#include <utility>

#include "run_loop_impl.hpp"
#include "scenario_start.hpp"

namespace aancf_runner {

namespace {

namespace scenarios = aancf::scenarios;

/// The mesh hook the options select, in one type: the adaptive driver of aancf-run (mesh_options.hpp) or none.
template <class Problem>
class scenario_mesh_hook {
public:
    explicit scenario_mesh_hook(const aancf::options::mesh_options& m) {
        if (m.adaptive()) adaptive_.emplace(m);
    }
    template <class Simulation>
    void prepare(Simulation& sim) {
        if (adaptive_) adaptive_->prepare(sim);
    }
    template <class Simulation>
    bool operator()(Simulation& sim) {
        return adaptive_ ? (*adaptive_)(sim) : false;
    }
    const std::vector<aancf::adaptation_log_entry>& events() const { return adaptive_ ? adaptive_->events() : none_; }

private:
    std::optional<aancf::options::adaptive_mesh<Problem>> adaptive_;
    std::vector<aancf::adaptation_log_entry> none_;
};

/// The cable of a scenario as aancf-run's dynamic analysis makes it (scenario_runner.cpp): on the mesh of its
/// adaptive statics where the run starts from them (their equilibrium kept as the start).
template <class Element>
struct scenario_cable {
    aancf::cable_problem<Element> cable;
    std::optional<Eigen::VectorXd> adapted_start;

    explicit scenario_cable(const scenarios::scenario& s) : cable(scenarios::make_problem<Element>(s)) {
        if (starts_from_adaptive_static(s)) {
            aancf_program::adaptive_mesh<aancf::cable_problem<Element>> mesh(s.mesh);
            adapted_start = adaptive_equilibrium(s, cable, mesh).last.q;
        }
    }
};

/// The stepped analysis with the chain solver `Solver` (aancf-run's choice: needs_nonsymmetric_solver()).
template <class Element, class Solver>
class simulation_of final : public scenario_simulation {
public:
    using problem_type = aancf::cable_problem<Element>;
    using hook_type = scenario_mesh_hook<problem_type>;
    static constexpr int dimension = problem_type::dim, node_dofs = problem_type::node_dofs;

    simulation_of(const scenarios::scenario& s, const aancf_program::program_parameters& p, scenario_cable<Element> c)
        : scenario_(s),
          dt_(p.integrator.dt),
          adapted_start_(std::move(c.adapted_start)),
          model_(model_of(scenario_)),
          run_(model_, p, std::move(c.cable), hook_type(p.mesh)) {
        run_.hook.prepare(run_.sim);
    }

    void advance_to(double t) override {
        run_.sim.run_to(t, dt_, [this](auto& sim) { return run_.change_mesh(sim); });
    }
    double time() const override { return run_.sim.state().t; }
    int dim() const override { return dimension; }
    std::size_t element_count() const override { return run_.sim.problem().mesh().element_count(); }
    Eigen::VectorXd q() const override { return run_.sim.state().q; }
    Eigen::VectorXd q_dot() const override { return run_.sim.state().q_dot; }
    Eigen::MatrixXd nodes() const override {
        const auto& q = run_.sim.state().q;
        const auto count = static_cast<Eigen::Index>(run_.sim.problem().mesh().node_count());
        Eigen::MatrixXd r(count, dimension);
        for (Eigen::Index j = 0; j < count; ++j) r.row(j) = q.template segment<dimension>(node_dofs * j).transpose();
        return r;
    }
    Eigen::VectorXd node_s() const override {
        const auto& mesh = run_.sim.problem().mesh();
        Eigen::VectorXd s(static_cast<Eigen::Index>(mesh.node_count()));
        for (std::size_t j = 0; j < mesh.node_count(); ++j) s(static_cast<Eigen::Index>(j)) = mesh.node_at(j).s;
        return s;
    }
    Eigen::VectorXd tip() const override { return run_.tip(); }
    simulation_counters counters() const override {
        const auto& c = run_.stepper.counters();
        return {c.steps, c.rejected_steps, c.newton_iterations, c.factorizations};
    }

private:
    /// The initial state as aancf-run makes it (scenario_runner.cpp's dynamic analysis): the adaptive statics'
    /// equilibrium on their adapted mesh, the static equilibrium, or the scenario's initial configuration.
    aancf_program::model_interface<Element> model_of(const scenarios::scenario& s) {
        aancf_program::model_interface<Element> model;
        model.name = "aancf";
        model.restartable = false;
        model.initial_state = [this, &s](const problem_type& cable, const aancf_program::program_parameters&) {
            aancf::dynamic_state<double> initial;
            initial.q = scenarios::initial_configuration(s, cable);
            initial.q_dot = scenarios::initial_velocity(s, cable);
            if (adapted_start_) {
                initial.q = *adapted_start_;
            } else if (s.analysis.start_from_static) {
                problem_type copy = cable;
                aancf::static_solver<> solver(s.analysis.statics);
                initial.q = solver.solve(copy, initial.q).q;
            }
            return initial;
        };
        return model;
    }

    scenarios::scenario scenario_;  ///< (model_'s functions refer to it)
    double dt_;
    std::optional<Eigen::VectorXd> adapted_start_;  ///< the adaptive statics' equilibrium, where the run starts there
    aancf_program::model_interface<Element> model_;
    aancf_program::cable_run<Element, hook_type, Solver> run_;
};

}  // namespace

std::unique_ptr<scenario_simulation> scenario_simulation::make(const scenarios::scenario& s,
                                                               const aancf_program::program_parameters& p) {
    if (s.analysis.type != "dynamic")
        throw std::invalid_argument(s.file + ": analysis.type is \"" + s.analysis.type +
                                    "\": a Simulation steps a dynamic analysis (run the scenario whole instead)");
    return aancf_program::with_element_type<true>(p.cable, [&](auto tag) -> std::unique_ptr<scenario_simulation> {
        using Element = typename decltype(tag)::type;
        scenario_cable<Element> cable(s);
        if (aancf_program::needs_nonsymmetric_solver(cable.cable, p.integrator.step_controlled()))
            return std::make_unique<simulation_of<Element, aancf_program::chain_solver_of<Element, false>>>(
                s, p, std::move(cable));
        return std::make_unique<simulation_of<Element, aancf_program::chain_solver_of<Element, true>>>(
            s, p, std::move(cable));
    });
}

}  // namespace aancf_runner

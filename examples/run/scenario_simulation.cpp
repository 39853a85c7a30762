/// scenario_simulation.hpp's implementation: the program layer's stepped_run (run_loop.hpp, compiled with the run
/// loop) of a scenario's cable, started as aancf-run starts its dynamic analysis (scenario_start.hpp).
#include "scenario_simulation.hpp"

#include <memory>
#include <stdexcept>
#include <utility>

#include "run_loop.hpp"
#include "scenario_start.hpp"

namespace aancf_runner {

namespace {

namespace scenarios = aancf::scenarios;

/// A scenario_simulation of the element type `Element`.
template <class Element>
class simulation_of final : public scenario_simulation {
public:
    using problem_type = aancf::cable_problem<Element>;
    static constexpr int dimension = problem_type::dim, node_dofs = problem_type::node_dofs;

    explicit simulation_of(std::unique_ptr<aancf_program::stepped_run<Element>> run) : run_(std::move(run)) {}

    void advance_to(double t) override { run_->advance_to(t); }
    double time() const override { return run_->state().t; }
    int dim() const override { return dimension; }
    std::size_t element_count() const override { return run_->problem().mesh().element_count(); }
    Eigen::VectorXd q() const override { return run_->state().q; }
    Eigen::VectorXd q_dot() const override { return run_->state().q_dot; }
    Eigen::MatrixXd nodes() const override {
        const auto& q = run_->state().q;
        const auto count = static_cast<Eigen::Index>(run_->problem().mesh().node_count());
        Eigen::MatrixXd r(count, dimension);
        for (Eigen::Index j = 0; j < count; ++j) r.row(j) = q.template segment<dimension>(node_dofs * j).transpose();
        return r;
    }
    Eigen::VectorXd node_s() const override {
        const auto& mesh = run_->problem().mesh();
        Eigen::VectorXd s(static_cast<Eigen::Index>(mesh.node_count()));
        for (std::size_t j = 0; j < mesh.node_count(); ++j) s(static_cast<Eigen::Index>(j)) = mesh.node_at(j).s;
        return s;
    }
    Eigen::VectorXd tip() const override { return run_->tip(); }
    simulation_counters counters() const override {
        const auto c = run_->counters();
        return {c.steps, c.rejected_steps, c.newton_iterations, c.factorizations};
    }

private:
    std::unique_ptr<aancf_program::stepped_run<Element>> run_;
};

}  // namespace

std::unique_ptr<scenario_simulation> scenario_simulation::make(const scenarios::scenario& s,
                                                               const aancf_program::program_parameters& p) {
    if (s.analysis.type != "dynamic")
        throw std::invalid_argument(s.file + ": analysis.type is \"" + s.analysis.type +
                                    "\": a Simulation steps a dynamic analysis (run the scenario whole instead)");
    return aancf_program::with_element_type<true>(p.cable, [&](auto tag) -> std::unique_ptr<scenario_simulation> {
        using Element = typename decltype(tag)::type;
        dynamic_start<Element> start(s);  // used while the run is made: its cable and initial state
        aancf_program::model_interface<Element> model;
        model.name = "aancf";
        model.restartable = false;
        model.make_problem = [&](const aancf_program::program_parameters&) { return start.make_problem(); };
        model.initial_state = [&](const aancf::cable_problem<Element>& cable,
                                  const aancf_program::program_parameters&) { return start.initial_state(cable); };
        return std::make_unique<simulation_of<Element>>(aancf_program::make_stepped_run<Element>(model, p));
    });
}

}  // namespace aancf_runner

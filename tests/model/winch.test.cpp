// Tests of the winch (include/aancf/model/winch.hpp, THEORY.md section 11.3): the transport operator T of the
// element at a winch against finite differences of a material point's motion; the paid-out length of each kind of
// time function against quadrature; and a vertical cable with a tip mass lowered and hoisted by a winch at either
// end: the tension at the winch against the inextensible (M + rhoA l)(g - l''), the model's mass equal to rhoA
// times its reference length at every step, no jump of the tension at a division, the energy balance with the
// winch's power, and a reel-in that stops at min_length.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "aancf/adaptivity/policy_state.hpp"
#include "aancf/adaptivity/winch_mesh.hpp"
#include "aancf/analysis/static_solver.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/model/winch.hpp"

namespace {
using vec2 = Eigen::Vector2d;
using vec8 = Eigen::Matrix<double, 8, 1>;
using tf = aancf::time_function<double>;

// r(s, t) of the element at a winch whose nodal vector moves as e(t) = e0 + t e1 + t^2 e2 and whose winch end
// moves by the paid-out length p(t) = u0 t + b t^2 / 2 (s_w = -p at the start, L0 + p at the end).
struct moving_element {
    aancf::cable_end at;
    double L0 = 2.0, u0 = 0.7, b = 0.3;
    vec8 e0, e1, e2;
    double paid(double t) const { return u0 * t + b * t * t / 2; }
    double length(double t) const { return L0 + paid(t); }
    vec8 nodal(double t) const { return e0 + t * e1 + t * t * e2; }
    // the local coordinate of material point s (s in [0, L0] at t = 0, measured from the far node at the end)
    double local(double s, double t) const { return at == aancf::cable_end::start ? s + paid(t) : s; }
    vec2 r(double s, double t) const {
        const auto shape = aancf::hermite_shape<double>(local(s, t), length(t));
        return aancf::interpolate(shape.value, nodal(t));
    }
};

void check_transport(aancf::cable_end at) {
    moving_element m;
    m.at = at;
    m.e0 << 0.1, -0.2, 0.9, 0.3, 2.1, 0.4, 1.1, -0.2;
    m.e1 << 0.3, 0.1, -0.2, 0.5, 0.2, -0.4, 0.3, 0.1;
    m.e2 << -0.1, 0.2, 0.1, -0.3, 0.4, 0.1, -0.2, 0.3;
    const double L = m.L0, u = m.u0, u_dot = m.b;
    const Eigen::Matrix4d T = aancf::winch_transport<double>(at, L);
    const Eigen::Matrix4d C = u_dot * T + u * u * (aancf::winch_transport_derivative<double>(at, L) + T * T);
    const vec8 material_rate = m.e1 + u * aancf::apply_nodal<2>(T, m.e0);
    const vec8 material_acceleration =
        2 * m.e2 + aancf::apply_nodal<2>(Eigen::Matrix4d(2 * u * T), m.e1) + aancf::apply_nodal<2>(C, m.e0);
    for (double s : {0.0, 0.3, 1.0, 1.7, 2.0}) {
        // central differences in t at a fixed material point: truncation h^2 |r'''| ~ 1e-8, round-off 1e-16/h^2 ~
        // 1e-8 for the second derivative with h = 1e-4
        const double h = 1e-4;
        const vec2 v_fd = (m.r(s, h) - m.r(s, -h)) / (2 * h);
        const vec2 a_fd = (m.r(s, h) - 2 * m.r(s, 0) + m.r(s, -h)) / (h * h);
        const auto shape = aancf::hermite_shape<double>(m.local(s, 0), L);
        const vec2 v = aancf::interpolate(shape.value, material_rate);
        const vec2 a = aancf::interpolate(shape.value, material_acceleration);
        CAPTURE(s);
        CHECK((v - v_fd).norm() < 1e-8 * (1 + v.norm()));
        CHECK((a - a_fd).norm() < 1e-5 * (1 + a.norm()));
    }
}

}  // namespace

TEST_CASE("the transport operator gives the velocity and acceleration of material points", "[winch]") {
    check_transport(aancf::cable_end::start);
    check_transport(aancf::cable_end::end);
}

TEST_CASE("time functions integrate exactly", "[winch]") {
    // against composite Simpson on 20000 panels (error ~ h^4 f'''' < 1e-12 on these smooth pieces; the kinks of
    // ramp, step and table sit on panel edges)
    const std::vector<tf> functions = {
        tf::constant(0.7),
        tf::ramp(0.5, 1.5, 0.2, 1.2),
        tf::smooth_step(0.25, 1.75, -0.5, 0.5),
        tf::sine(0.3, 0.8, 0.2, 0.5, 1.7, 0.1),
        tf::table({0.0, 0.5, 1.5}, {0.0, 1.0, -0.5}),
        tf::custom([](double t) { return std::cos(t); }, [](double t) { return -std::sin(t); },
                   [](double t) { return -std::cos(t); })};
    for (const tf& f : functions) {
        const double a = -0.5, b = 2.0;
        const int n = 20000;
        const double h = (b - a) / n;
        double simpson = f(a).value + f(b).value;
        for (int k = 1; k < n; ++k) simpson += (k % 2 ? 4 : 2) * f(a + k * h).value;
        simpson *= h / 3;
        CAPTURE(f.name());
        CHECK(f.integral(a, b) == Approx(simpson).margin(1e-9));
        CHECK(f.integral(a, 0.7) + f.integral(0.7, b) == Approx(f.integral(a, b)).margin(1e-14));
    }
    // a step's integral is its two values times their spans (Simpson would smear the jump)
    CHECK(tf::step(1.0, 0.3, -0.4).integral(-0.5, 2.0) == Approx(0.3 * 1.5 - 0.4 * 1.0).margin(1e-15));
}

namespace {
// A vertical cable of 10 m (rhoA = 1 kg/m, EA = 1e8 N, EI = 10 N m^2) with a 10 kg tip mass, hanging from a winch
// at (0, 0) on 10 elements of 1 m, started from its static equilibrium.
constexpr double rhoA = 1.0, tip_mass = 10.0, g = 9.81, L0 = 10.0;

struct lowering_run {
    std::vector<double> t, tension, exact, mass_error, energy, length;
    std::vector<bool> changed;
    double winch_work = 0;  ///< [J] what left the model at the winch (W_d without damping or drag)
    int divisions = 0, merges = 0;
    bool stopped = false;
};

using problem_type = aancf::cable_problem<>;

// The cable with its winch (at the top, at its start or end), and its static equilibrium.
std::pair<problem_type, Eigen::VectorXd> lowering_model(aancf::cable_end at, const tf& rate, double min_length = 0) {
    const auto properties = aancf::cable_properties<double>::resultants(1e8, 10.0, rhoA, 0.0);
    problem_type cable(aancf::line_mesh<double>(L0, 10), properties, {}, vec2(0, -g));
    const bool top_start = at == aancf::cable_end::start;
    // the winch at the top: at the start, the cable runs down from it; at the end, it runs up to it
    Eigen::VectorXd q = top_start ? cable.straight_configuration(vec2(0, 0), vec2(0, -1))
                                  : cable.straight_configuration(vec2(0, -L0), vec2(0, 1));
    const std::size_t top = top_start ? cable.start_node_id() : cable.end_node_id();
    const std::size_t bottom = top_start ? cable.end_node_id() : cable.start_node_id();
    cable.add_constraint(aancf::pinned_node<double>(top, vec2(0, 0)));
    cable.add_point_mass({bottom, tip_mass});
    aancf::winch<double> w;
    w.at = at;
    w.rate = rate;
    w.min_length = min_length;
    cable.set_winch(w);
    q = aancf::static_solver<>().solve(cable, q).q;
    return {std::move(cable), std::move(q)};
}

lowering_run run_lowering(aancf::cable_end at, const tf& rate, double t_end, double min_length = 0) {
    auto [cable, q] = lowering_model(at, rate, min_length);
    aancf::hht_index3<> stepper(aancf::hht_options{-0.05});
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
    aancf::simulation<problem_type, aancf::hht_index3<>> sim(cable, stepper, {0.0, q, zero});
    lowering_run out;
    const auto record = [&](bool changed) {
        const auto& s = sim.state();
        cable.set_time(s.t);
        out.t.push_back(s.t);
        out.tension.push_back(-s.lambda(1));  // the reaction on the cable at the exit, up
        const double l = cable.mesh().length(), l_dd = cable.winch_rate(s.t).second;
        out.length.push_back(l);
        out.exact.push_back((tip_mass + rhoA * l) * (g - l_dd));
        out.mass_error.push_back(cable.total_mass() - (tip_mass + rhoA * l));
        out.energy.push_back(sim.energies().total);
        out.changed.push_back(changed);
        out.stopped = out.stopped || cable.winch_stopped(s.t);
    };
    record(false);
    sim.run_to(t_end, 1e-3, [&](auto& s) {
        const auto action = aancf::update_winch_mesh_action(s.problem(), s.mutable_state());
        out.divisions += action == aancf::winch_mesh_action::divided;
        out.merges += action == aancf::winch_mesh_action::merged;
        if (action != aancf::winch_mesh_action::none) s.on_topology_change();
        record(action != aancf::winch_mesh_action::none);
        return false;
    });
    out.winch_work = sim.dissipated_energy();
    return out;
}

void check_lowering(const lowering_run& run, double rate_tolerance) {
    double worst = 0, worst_mass = 0, jump_at_change = 0, jump_elsewhere = 0;
    for (std::size_t k = 0; k < run.t.size(); ++k) {
        worst = std::max(worst, std::abs(run.tension[k] - run.exact[k]) / run.exact[k]);
        worst_mass = std::max(worst_mass, std::abs(run.mass_error[k]));
        if (k == 0) continue;
        const double jump = std::abs(run.tension[k] - run.tension[k - 1]);
        (run.changed[k] ? jump_at_change : jump_elsewhere) =
            std::max(run.changed[k] ? jump_at_change : jump_elsewhere, jump);
    }
    const double energy_drift = std::abs(run.energy.back() - run.energy.front());
    INFO("worst relative tension error " << worst << ", mass error " << worst_mass << " kg, largest tension step "
                                         << jump_at_change << " N at a mesh change, " << jump_elsewhere
                                         << " N elsewhere, energy drift " << energy_drift << " J of " << run.winch_work
                                         << " J");
    CHECK(worst < rate_tolerance);
    // the masses are sums of rhoA L_e over elements whose lengths add up to the mesh's: round-off of 20 kg
    CHECK(worst_mass < 1e-12);
    CHECK(jump_at_change <= jump_elsewhere);
    // T + U + V + W_d with the winch's power in W_d (simulation.hpp): the semi-discrete balance is exact (the test
    // below), the time integration's error at dt = 1e-3 s on this smooth motion is measured at 3e-9 of the winch's
    // work (330 J): bound 1e-7 of it
    CHECK(energy_drift < 1e-7 * std::abs(run.winch_work));
}
}  // namespace

TEST_CASE("a winch lowers a cable with a tip mass: T = (M + rhoA l)(g - l'')", "[winch]") {
    // paid out at up to 0.5 m/s by a smooth step over 1 s, then held: 1.75 m in 4.5 s, two divisions
    const tf rate = tf::smooth_step(0.5, 1.5, 0.0, 0.5);
    for (auto at : {aancf::cable_end::start, aancf::cable_end::end}) {
        const lowering_run run = run_lowering(at, rate, 4.5);
        CHECK(run.length.back() == Approx(L0 + rate.integral(0.0, 4.5)).epsilon(1e-14));
        CHECK(run.divisions >= 2);
        // the inextensible law holds to the stretch (the static strain is at most 2e-6) and the axial waves that
        // the rate's change starts (period 4 l / c = 4 ms): 1e-3
        check_lowering(run, 1e-3);
    }
}

TEST_CASE("a winch hoists a cable and stops at min_length", "[winch]") {
    const tf rate = tf::smooth_step(0.5, 1.5, 0.0, -0.5);
    // 1.75 m would be reeled in by 4.5 s; min_length stops it at 9 m
    const lowering_run run = run_lowering(aancf::cable_end::start, rate, 4.5, 9.0);
    CHECK(run.merges >= 1);
    CHECK(run.stopped);
    CHECK(run.length.back() == Approx(9.0).epsilon(1e-14));
}

TEST_CASE("the energy that enters at a winch closes the balance of the semi-discrete equations", "[winch]") {
    // Along any motion q(t) = q + t v + t^2/2 a, E = T(material rates) + U + V changes by
    //   dE/dt = e_hat^T (M a_hat - Q_elastic - Q_gravity) + P_in,
    // P_in the power the material carries in (winch_power with lambda = 0); checked by central differences
    // (h = 1e-5 s: truncation h^2 E''' ~ 1e-9 W, round-off 1e-13 J / h ~ 1e-8 W).
    for (auto at : {aancf::cable_end::start, aancf::cable_end::end}) {
        using problem_type = aancf::cable_problem<>;
        const auto properties = aancf::cable_properties<double>::resultants(1e5, 10.0, rhoA, 0.0);
        problem_type cable(aancf::line_mesh<double>(4.0, 4), properties, {}, vec2(0.3, -g));
        aancf::winch<double> w;
        w.at = at;
        w.rate = tf::sine(0.4, 3.0, 0.3, 0.0, 1e9, 0.5);
        cable.set_winch(w);
        Eigen::VectorXd q = cable.straight_configuration(vec2(0.1, 0.2), vec2(1, -0.3));
        Eigen::VectorXd v(q.size()), a(q.size());
        for (Eigen::Index k = 0; k < q.size(); ++k) {
            q(k) += 0.01 * std::sin(1.3 * k);
            v(k) = 0.2 * std::cos(0.7 * k + 0.4);
            a(k) = 0.5 * std::sin(0.9 * k + 1.1);
        }
        const double t0 = 0.4;
        const auto energy = [&](double dt) {
            const Eigen::VectorXd qt = q + dt * v + dt * dt / 2 * a, vt = v + dt * a;
            cable.set_time(t0 + dt);
            return cable.kinetic_energy(qt, vt) + cable.strain_energy(qt) + cable.gravity_potential(qt);
        };
        const double h = 1e-5;
        const double rate_fd = (energy(h) - energy(-h)) / (2 * h);
        cable.set_time(t0);
        const Eigen::VectorXd e_hat = cable.material_rates(t0, q, v);
        const Eigen::VectorXd a_hat = cable.material_accelerations(t0, q, v, a);
        Eigen::VectorXd inertia;
        cable.mass_times(q, a_hat, inertia);
        Eigen::VectorXd elastic = Eigen::VectorXd::Zero(q.size());
        for (std::size_t i = 0; i < cable.elements().size(); ++i) {
            Eigen::Matrix<double, 8, 1> Qe;
            cable.element(i).internal_forces(q.segment<8>(4 * i), Eigen::Matrix<double, 8, 1>::Zero().eval(), Qe);
            elastic.segment<8>(4 * i) += Qe;
        }
        const double carried = cable.winch_power(t0, q, v, Eigen::VectorXd::Zero(cable.constraint_count()));
        const double rate = e_hat.dot(inertia - elastic - cable.gravity_force()) + carried;
        CAPTURE(int(at), rate, rate_fd, carried);
        CHECK(rate == Approx(rate_fd).margin(1e-6 * (1 + std::abs(rate))));
    }
}

TEST_CASE("a restart from a checkpoint during payout is bit-exact", "[winch]") {
    // the run to 4.3 s, and the same run stopped at 2.3 s (after the first division), saved as aancf's programs
    // save a checkpoint (the mesh's nodes, the state, the stepper and the simulation), restored on a problem made
    // afresh and continued to 4.3 s (a second division on the way): the same bits
    const tf rate = tf::smooth_step(0.5, 1.5, 0.0, 0.5);
    const auto hook = [](auto& s) { return aancf::update_winch_mesh(s.problem(), s.mutable_state()); };
    const double dt = 1e-3;
    auto [cable, q] = lowering_model(aancf::cable_end::start, rate);
    aancf::hht_index3<> stepper(aancf::hht_options{-0.05});
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
    aancf::simulation<problem_type, aancf::hht_index3<>> sim(cable, stepper, {0.0, q, zero});
    sim.run_to(2.3, dt, hook);
    REQUIRE(cable.mesh().element_count() == 11);
    const auto nodes = cable.mesh().nodes();
    const std::size_t next_id = cable.mesh().next_id(), version = cable.mesh().topology_version();
    const aancf::dynamic_state<double> saved = sim.state();
    const std::string stepper_bytes = aancf::state_bytes(stepper), simulation_bytes = aancf::state_bytes(sim);
    sim.run_to(4.3, dt, hook);
    REQUIRE(cable.mesh().element_count() == 12);

    auto [fresh, q_fresh] = lowering_model(aancf::cable_end::start, rate);
    aancf::hht_index3<> fresh_stepper(aancf::hht_options{-0.05});
    aancf::simulation<problem_type, aancf::hht_index3<>> restarted(fresh, fresh_stepper, {0.0, q_fresh, zero});
    fresh.restore_mesh(aancf::line_mesh<double>::restore(nodes, next_id, version));
    aancf::load_state_bytes(restarted, simulation_bytes, "simulation");
    restarted.restart_from_checkpoint(saved);
    aancf::load_state_bytes(fresh_stepper, stepper_bytes, "stepper");
    fresh_stepper.restart_from_checkpoint(fresh, restarted.state());
    restarted.resume_to(4.3, dt, hook, restarted.position());

    REQUIRE(fresh.mesh().element_count() == cable.mesh().element_count());
    for (std::size_t j = 0; j < fresh.mesh().node_count(); ++j)
        CHECK(fresh.mesh().node_at(j).s == cable.mesh().node_at(j).s);
    CHECK(restarted.state().t == sim.state().t);
    CHECK((restarted.state().q.array() == sim.state().q.array()).all());
    CHECK((restarted.state().q_dot.array() == sim.state().q_dot.array()).all());
    CHECK((restarted.state().lambda.array() == sim.state().lambda.array()).all());
    CHECK(restarted.energies().total == sim.energies().total);
}

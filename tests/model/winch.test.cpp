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
#include <optional>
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
    std::vector<double> t, tension, exact, mass_error, energy, length, rate;
    std::vector<bool> changed;
    double winch_work = 0;  ///< [J] what left the model at the winch (W_d without damping or drag)
    int divisions = 0, merges = 0;
    bool stopped = false;
};

using problem_type = aancf::cable_problem<>;

// The cable with its winch (at the top, at its start or end), and its static equilibrium.
// With `tension`, a constant-tension winch (THEORY.md section 11.6) up to max_rate; rate is then not used.
std::pair<problem_type, Eigen::VectorXd> lowering_model(aancf::cable_end at, const tf& rate, double min_length = 0,
                                                        std::optional<tf> tension = std::nullopt, double max_rate = 0) {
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
    w.tension = std::move(tension);
    w.max_rate = max_rate;
    cable.set_winch(w);
    q = aancf::static_solver<>().solve(cable, q).q;
    return {std::move(cable), std::move(q)};
}

lowering_run run_lowering(aancf::cable_end at, const tf& rate, double t_end, double min_length = 0,
                          std::optional<tf> tension = std::nullopt, double max_rate = 0) {
    auto model = lowering_model(at, rate, min_length, std::move(tension), max_rate);
    problem_type& cable = model.first;  // (C++17 lambdas cannot capture structured bindings)
    Eigen::VectorXd& q = model.second;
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
        out.rate.push_back(cable.winch_rate(s.t).first);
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

// energy_tolerance: of the winch's work (the default: a prescribed rate's; see the check)
void check_lowering(const lowering_run& run, double rate_tolerance, double energy_tolerance = 1e-7) {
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
    CHECK(energy_drift < energy_tolerance * std::abs(run.winch_work));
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

namespace {
/// Runs the model make() gives to t_end, and the same run stopped at t_stop, saved as aancf's programs save a
/// checkpoint (the mesh's nodes, the state, the stepper, the simulation and a constant-tension winch's drive),
/// restored on a model made afresh and continued to t_end: the same bits. Returns the element counts at t_stop and
/// t_end.
template <class Make>
std::pair<std::size_t, std::size_t> check_restart_bit_exact(const Make& make, double t_stop, double t_end) {
    const auto hook = [](auto& s) { return aancf::update_winch_mesh(s.problem(), s.mutable_state()); };
    const double dt = 1e-3;
    auto [cable, q] = make();
    aancf::hht_index3<> stepper(aancf::hht_options{-0.05});
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
    aancf::simulation<problem_type, aancf::hht_index3<>> sim(cable, stepper, {0.0, q, zero});
    sim.run_to(t_stop, dt, hook);
    const std::size_t stopped_with = cable.mesh().element_count();
    const auto nodes = cable.mesh().nodes();
    const std::size_t next_id = cable.mesh().next_id(), version = cable.mesh().topology_version();
    const aancf::dynamic_state<double> saved = sim.state();
    const std::string stepper_bytes = aancf::state_bytes(stepper), simulation_bytes = aancf::state_bytes(sim);
    const bool drive = cable.winch_holds_tension();
    const std::string drive_bytes = drive ? aancf::state_bytes(cable.winch_drive()) : std::string();
    sim.run_to(t_end, dt, hook);

    auto [fresh, q_fresh] = make();
    aancf::hht_index3<> fresh_stepper(aancf::hht_options{-0.05});
    aancf::simulation<problem_type, aancf::hht_index3<>> restarted(fresh, fresh_stepper, {0.0, q_fresh, zero});
    fresh.restore_mesh(aancf::line_mesh<double>::restore(nodes, next_id, version));
    if (drive) aancf::load_state_bytes(fresh.winch_drive(), drive_bytes, "winch drive");
    aancf::load_state_bytes(restarted, simulation_bytes, "simulation");
    restarted.restart_from_checkpoint(saved);
    aancf::load_state_bytes(fresh_stepper, stepper_bytes, "stepper");
    fresh_stepper.restart_from_checkpoint(fresh, restarted.state());
    restarted.resume_to(t_end, dt, hook, restarted.position());

    REQUIRE(fresh.mesh().element_count() == cable.mesh().element_count());
    for (std::size_t j = 0; j < fresh.mesh().node_count(); ++j)
        CHECK(fresh.mesh().node_at(j).s == cable.mesh().node_at(j).s);
    CHECK(restarted.state().t == sim.state().t);
    CHECK((restarted.state().q.array() == sim.state().q.array()).all());
    CHECK((restarted.state().q_dot.array() == sim.state().q_dot.array()).all());
    CHECK((restarted.state().lambda.array() == sim.state().lambda.array()).all());
    if (drive) CHECK(aancf::state_bytes(fresh.winch_drive()) == aancf::state_bytes(cable.winch_drive()));
    CHECK(restarted.energies().total == sim.energies().total);
    return {stopped_with, cable.mesh().element_count()};
}
}  // namespace

TEST_CASE("a restart from a checkpoint during payout is bit-exact", "[winch]") {
    // stopped at 2.3 s (after the first division), continued to 4.3 s (a second division on the way)
    const tf rate = tf::smooth_step(0.5, 1.5, 0.0, 0.5);
    const auto [at_stop, at_end] =
        check_restart_bit_exact([&] { return lowering_model(aancf::cable_end::start, rate); }, 2.3, 4.3);
    CHECK(at_stop == 11);
    CHECK(at_end == 12);
}

namespace {
// The set tension of the constant-tension runs: the static 196.2 N ((M + rhoA l) g) down to 180 N by a smooth step
// over [0.5, 1.5] s (slow against the axial period, 6 ms: no axial wave), then held.
const tf set_tension = tf::smooth_step(0.5, 1.5, (tip_mass + rhoA * L0) * g, 180.0);

// l(t) of the inextensible limit, (M + rhoA l) l'' = (M + rhoA l) g - T_set(t), l(0) = L0, l'(0) = 0, with l' held
// at max_rate once it reaches it; classical Runge-Kutta with 1e-4 s (error ~ h^4 l^(5) ~ 1e-16 m), sampled at t.
std::pair<double, double> inextensible_length(double t_end, double max_rate) {
    double l = L0, v = 0;
    const auto acceleration = [&](double t, double length, double speed) {
        const double a = g - set_tension(t).value / (tip_mass + rhoA * length);
        return speed >= max_rate && a > 0 ? 0.0 : a;
    };
    const int n = static_cast<int>(std::lround(t_end / 1e-4));
    const double h = t_end / n;
    for (int k = 0; k < n; ++k) {
        const double t = k * h;
        const double k1l = v, k1v = acceleration(t, l, v);
        const double k2l = v + h / 2 * k1v, k2v = acceleration(t + h / 2, l + h / 2 * k1l, v + h / 2 * k1v);
        const double k3l = v + h / 2 * k2v, k3v = acceleration(t + h / 2, l + h / 2 * k2l, v + h / 2 * k2v);
        const double k4l = v + h * k3v, k4v = acceleration(t + h, l + h * k3l, v + h * k3v);
        l += h / 6 * (k1l + 2 * k2l + 2 * k3l + k4l);
        v = std::min(v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v), max_rate);
    }
    return {l, v};
}
}  // namespace

TEST_CASE("a constant-tension winch holds its tension and pays out as the inextensible law says", "[winch]") {
    // max_rate 3 m/s: not reached by 2.5 s (2.1 m/s at 3 s)
    for (auto at : {aancf::cable_end::start, aancf::cable_end::end}) {
        CAPTURE(int(at));
        const lowering_run run = run_lowering(at, tf::constant(0), 2.5, 0, set_tension, 3.0);
        double worst_tension = 0, worst_length = 0, worst_rate = 0;
        for (std::size_t k = 0; k < run.t.size(); k += 50) {
            const auto [l, u] = inextensible_length(run.t[k], 3.0);
            const double T_set = set_tension(run.t[k]).value;
            if (!run.changed[k]) worst_tension = std::max(worst_tension, std::abs(run.tension[k] - T_set) / T_set);
            worst_length = std::max(worst_length, std::abs(run.length[k] - l));
            worst_rate = std::max(worst_rate, std::abs(run.rate[k] - u));
        }
        INFO("tension error " << worst_tension << " of T_set, length error " << worst_length << " m, rate error "
                              << worst_rate << " m/s");
        // the drive's secant stops within its tolerance, 1e-6 of T_set (steps without a division; at a division
        // the stepper's restart solves the multipliers afresh, measured 4e-6)
        CHECK(worst_tension <= 1.01e-6);
        // the inextensible law: the cable's stretch, T l / EA = 2e-5 m, changes by 10 % as the tension falls and the
        // cable grows; the time error, measured at dt = 2e-3, 1e-3 and 5e-4 s, is below that: 3e-5 m and 3e-5 m/s
        CHECK(worst_length < 3e-5);
        CHECK(worst_rate < 3e-5);
        CHECK(run.divisions >= 1);
        // the same balances as a prescribed winch: the winch's tension against (M + rhoA l)(g - l''), the model's
        // mass, no jump at a division, the energy with the winch's power; the drive's rate is linear over each step
        // (its u' jumps between steps), so the balance's time error is larger than a smooth rate's: measured
        // 1.35e-7 of the work at dt = 1e-3 s and 4.0e-8 at 5e-4 s (second order): bound 5e-7
        check_lowering(run, 1e-3, 5e-7);
    }
}

TEST_CASE("a constant-tension winch runs at max_rate once it reaches it", "[winch]") {
    // max_rate 1 m/s: reached at about 1.9 s; then the tension rises with the weight the winch cannot let go of
    const double max_rate = 1.0;
    const lowering_run run = run_lowering(aancf::cable_end::start, tf::constant(0), 2.5, 0, set_tension, max_rate);
    std::size_t reached = 0;
    while (reached < run.rate.size() && run.rate[reached] < max_rate) ++reached;
    REQUIRE(reached < run.rate.size());
    const auto [l_at_limit, u] = inextensible_length(run.t[reached], max_rate);
    CAPTURE(run.t[reached], u, l_at_limit, run.length[reached]);
    CHECK(run.t[reached] > 1.5);
    CHECK(run.t[reached] < 2.3);
    for (std::size_t k = reached; k < run.t.size(); ++k) {
        CHECK(run.rate[k] == max_rate);
        // the length grows at max_rate from where it reached it (the step's end rate is max_rate exactly)
        CHECK(run.length[k] == Approx(run.length[reached] + max_rate * (run.t[k] - run.t[reached])).margin(1e-12));
    }
    // beyond the limit the winch holds more than T_set: at the end T = (M + rhoA l) g within the axial ringing
    // that the stop of the acceleration (0.5 m/s^2 of 22 kg) starts, about 11 N
    CHECK(run.tension.back() > set_tension(2.5).value);
    CHECK(std::abs(run.length.back() - inextensible_length(2.5, max_rate).first) < 1e-3);
}

TEST_CASE("a constant-tension winch that reels in stops at min_length", "[winch]") {
    // 200 N holds more than the weight: the winch reels in (l'' = g - 200 / 20 < 0) until 9.8 m, reached at about
    // 2.3 s at 0.3 m/s: the stop (the winch does not decelerate) starts an axial snap of Z u = 3 kN in the cable
    const tf pull = tf::smooth_step(0.5, 1.5, (tip_mass + rhoA * L0) * g, 200.0);
    const lowering_run run = run_lowering(aancf::cable_end::start, tf::constant(0), 3.0, 9.8, pull, 2.0);
    CHECK(run.stopped);
    // never below it; at it the winch reels in no more, and pays out when the snap pulls harder than 200 N
    const double shortest = *std::min_element(run.length.begin(), run.length.end());
    CHECK(shortest == Approx(9.8).epsilon(1e-14));
    for (std::size_t k = 0; k < run.t.size(); ++k)
        if (run.length[k] <= 9.8) CHECK(run.rate[k] >= 0.0);
}

TEST_CASE("a restart from a checkpoint of a constant-tension winch is bit-exact", "[winch]") {
    // with the drive's state (aancf::tension_drive) in the checkpoint; a division after it
    const auto [at_stop, at_end] = check_restart_bit_exact(
        [] { return lowering_model(aancf::cable_end::start, tf::constant(0), 0, set_tension, 3.0); }, 1.7, 2.5);
    CHECK(at_stop == 10);
    CHECK(at_end == 11);
}

TEST_CASE("a constant-tension winch's bad input names the parameter", "[winch]") {
    CHECK_THROWS_WITH(aancf::tension_drive(tf::constant(100), 0.0, 1e-6), Catch::Contains("max_rate"));
    CHECK_THROWS_WITH(aancf::tension_drive(tf::constant(100), 1.0, 0.0), Catch::Contains("tension_tolerance"));
    aancf::tension_drive drive(tf::constant(100), 1.0, 1e-6);
    drive.begin_step(1.0, 1e-3, -1.0);
    CHECK_THROWS_AS(drive.begin_step(0.5, 1e-3, -1.0), std::logic_error);  // a step before the drive's last one
}

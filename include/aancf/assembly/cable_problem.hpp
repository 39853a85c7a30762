#pragma once
/// @file cable_problem.hpp
/// A chain of ANCF cable elements with supports and loads, assembled as the constrained dynamic
/// problem M q_dd + Phi_q^T lambda = Q(q, q_dot, t), Phi(q, t) = 0 (THEORY.md section 2).
///
/// This is the interface an integrator or an analysis sees (the HHT stepper knows nothing else):
///   dofs(), constraint_count(), topology_version()
///   iteration_matrix_pattern(upper_triangle_only), constraint_jacobian_pattern()  -- sparsity, fixed per topology
///   forces(t, q, q_dot, Q), mass_times(v, out), mass_matrix()
///   mass_times(q, v, out), mass_matrix(q)                          -- with the loads' mass M(q) (added mass)
///   forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, symmetric, Q, A)   -- A = c_M M + c_D D + c_K K
///   constraints(t, q, Phi, Phi_q), constraint_acceleration_rhs(t, q, q_dot, gamma)
///   check_model(t, q, purpose)                                    -- model validation before a run
///   coordinate_position_scales()                                  -- how far each coordinate moves the cable
///   load_factor(), set_load_factor(f)                             -- what the static solver steps
///
/// Its pieces, each in its own header: the chain pattern, scatter and shared mass blocks (chain_assembler.hpp),
/// what it asks of its Element (cable_element.hpp), the constraint rows (constraint_rows.hpp), model validation
/// (model_check.hpp), the energies and momenta (observables.hpp, free functions; members of the same names call
/// them), and the loads, each a type (loads/*.hpp) held with their caches in external_loads.hpp; a new load is
/// added with add_line_load (loads/line_load.hpp) or add_point_load (loads/point_load.hpp).
///
/// Q = Q_internal(q, q_dot) + load_factor * Q_external(q, q_dot, t): the external part is gravity (on the cable
/// and the point masses), distributed loads, point forces (dead or follower), and the line and point loads added
/// as types, in that order; the load factor is 1 unless a static solver steps it.
///
///     aancf::cable_problem<> cable(aancf::line_mesh<double>(3.0, 36), props);
///     cable.set_gravity({0, -9.81});
///     cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
///     Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0});
///     cable.check_model(0.0, q);                        // throws naming a contradictory support, ...
///     Eigen::Vector2d tip = cable.tip_position(q);
///
///     aancf::cable_problem<aancf::spatial_cable_element<>> cable3d(aancf::line_mesh<double>(3.0, 36), props);
///     cable3d.set_gravity({0, -9.81, 0});
///     cable3d.add_constraint(aancf::pinned_node<double, 3>(0, {0, 0, 0}));
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/assembly/cable_element.hpp"
#include "aancf/assembly/chain_assembler.hpp"
#include "aancf/assembly/constraint_rows.hpp"
#include "aancf/assembly/external_loads.hpp"
#include "aancf/assembly/model_check.hpp"
#include "aancf/assembly/observables.hpp"
#include "aancf/element/ancf_cable.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/loads/any_line_load.hpp"
#include "aancf/mesh/line_mesh.hpp"
#include "aancf/model/cable_properties.hpp"
#include "aancf/model/constraints.hpp"
#include "aancf/model/loads.hpp"
#include "aancf/model/winch.hpp"
#include "aancf/model/winch_drive.hpp"

namespace aancf {

template <class Element = ancf_cable_element<double>>
class cable_problem {
    static_assert(
        detail::is_cable_element<Element>::value,
        "cable_problem<Element>: Element must provide what ancf_cable_element does (scalar_type, element_vector, "
        "element_matrix, Element(length, cable_properties, quadrature_orders), mass_matrix(), gravity_force(g), "
        "internal_forces(e, e_dot, Q), internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Q, A), "
        "strain_energy(e), damping_power(e, e_dot), position/slope/curvature/axial_strain_at(e, x), "
        "bending_angle(e)); see the list in assembly/cable_element.hpp");

public:
    using element_type = Element;
    using scalar = typename Element::scalar_type;
    using vector = Eigen::Matrix<scalar, Eigen::Dynamic, 1>;
    static constexpr int dim = detail::element_dimension<Element>::value;  ///< 2 (planar) or 3 (spatial)
    static_assert(dim == 2 || dim == 3, "cable_problem: Element::dimension must be 2 or 3");
    static constexpr int node_dofs = 2 * dim;     ///< [r_j; r_x,j]
    static constexpr int element_dofs = 4 * dim;  ///< two nodes
    /// A position, slope, force or gravity vector (2 or 3 components).
    using space_vector = Eigen::Matrix<scalar, dim, 1>;
    using point_force_type = point_force<scalar, dim>;
    using distributed_load_type = distributed_load<scalar, dim>;
    using sparse_matrix = Eigen::SparseMatrix<scalar>;
    using assembler_type = chain_assembler<scalar, dim>;
    using line_load_type = any_line_load<Element>;
    using loads_type = external_loads<Element>;

    /// A cable on `mesh` with uniform `properties`; gravity [m/s^2], a vector, none by default (a program
    /// sets it from its input, e.g. {0, -9.81}; set_gravity() changes it later).
    cable_problem(line_mesh<scalar> mesh, const cable_properties<scalar>& properties, quadrature_orders orders = {},
                  const space_vector& gravity = space_vector::Zero())
        : mesh_(std::move(mesh)), properties_(properties), orders_(orders) {
        properties_.validate();
        check_gravity(gravity);
        gravity_ = gravity;
        rebuild();
    }

    /// Sets the gravitational acceleration [m/s^2] (each component finite); rebuilds the gravity force.
    void set_gravity(const space_vector& gravity) {
        check_gravity(gravity);
        gravity_ = gravity;
        rebuild();
    }

    // --- the model -------------------------------------------------------------------------------
    const line_mesh<scalar>& mesh() const { return mesh_; }
    const cable_properties<scalar>& properties() const { return properties_; }
    quadrature_orders orders() const { return orders_; }
    const space_vector& gravity() const { return gravity_; }
    /// Gravity on the cable as a line load (loads/gravity.hpp; the point masses' weights are theirs).
    gravity_load<scalar, dim> gravity_on_cable() const { return {gravity_, properties_.mass_per_length()}; }
    const std::vector<Element>& elements() const { return elements_; }
    const Element& element(std::size_t i) const { return elements_.at(i); }
    const std::vector<node_constraint<scalar>>& constraint_list() const { return constraints_; }

    /// Adds a constraint; its nodes must exist. Rebuilds the constraint rows.
    void add_constraint(node_constraint<scalar> constraint) {
        for (std::size_t id : constraint.node_ids) node_index_or_throw(id, constraint.name.c_str());
        require_parameter(constraint.rows >= 1 && constraint.evaluate && constraint.acceleration_rhs, "cable_problem",
                          (constraint.name + " rows/evaluate/acceleration_rhs").c_str(), "set", constraint.rows);
        constraints_.push_back(std::move(constraint));
        rebuild();
    }
    void add_point_mass(const point_mass<scalar>& mass) {
        node_index_or_throw(mass.node_id, "point_mass");
        require_non_negative(mass.mass, "point_mass", "mass", "kg");
        point_masses_.push_back(mass);
        rebuild();
    }
    /// Adds a point force (its function must not be empty). A follower force (force_frame::tangent) exists in
    /// the plane only: the spatial cable has no normal frame (no torsion), so there it is refused.
    void add_point_force(point_force_type force) {
        node_index_or_throw(force.node_id, "point_force");
        if (!force.force)
            throw std::invalid_argument("cable_problem: the point force on node " + std::to_string(force.node_id) +
                                        " has an empty force function");
        if (dim == 3 && force.frame == force_frame::tangent)
            throw std::invalid_argument("cable_problem: the point force on node " + std::to_string(force.node_id) +
                                        " is a follower force (frame tangent), which the spatial cable does not "
                                        "define (no normal frame without torsion); give it in the global frame");
        loads_.point_forces.push_back(std::move(force));
    }
    /// Adds a distributed load on [start, end] (0 <= start < end; end clipped to the cable's length).
    void add_distributed_load(distributed_load_type load) {
        load.check_on(mesh_.node_at(0).s, mesh_.nodes().back().s);
        loads_.distributed_loads.push_back(std::move(load));
        rebuild();
    }
    /// Adds a line load of any type L that meets the requirements of loads/line_load.hpp (checked at compile
    /// time): a foundation, a fluid's drag, ... . It acts from now on, after the loads above, scaled by the
    /// load factor as they are.
    template <class L>
    void add_line_load(L load) {
        static_assert((check_line_load<L, scalar, dim>(), true));
        loads_.line_loads.emplace_back(std::move(load));
        loads_.line_loads.back().rebuild(mesh_, elements_);
    }
    /// Adds a point load of any type P that meets the requirements of loads/point_load.hpp (checked at
    /// compile time): a spring to a fixed point, a buoy, ... . Its node must exist.
    template <class P>
    void add_point_load(P load) {
        static_assert((check_point_load<P, scalar, dim>(), true));
        node_index_or_throw(load.node_id, "point load");
        loads_.point_loads.emplace_back(std::move(load));
    }
    // --- a winch at an end (model/winch.hpp; THEORY.md section 11.3) -----------------------------------------
    /// Sets the cable's winch, at its start or end node, whose exit the caller fixes with a support (a pinned
    /// node). The element at it grows and shrinks with the paid-out length (winch_coordinate); winch_mesh.hpp
    /// divides and merges it. Throws std::invalid_argument naming the parameter: a second winch, a winch node
    /// that carries a point mass, force or load, a negative min_length or one not below the cable's length, a
    /// negative element_length or start_time that is not finite.
    void set_winch(winch<scalar> w) {
        require_parameter(!winch_, "cable_problem::set_winch", "winch", "at most one per cable", 2);
        require_non_negative(w.min_length, "winch", "min_length", "m");
        require_parameter(w.min_length < mesh_.length(), "winch", "min_length", "below the cable's length",
                          w.min_length, "m");
        require_non_negative(w.element_length, "winch", "element_length", "m");
        require_parameter(is_finite(w.start_time), "winch", "start_time", "finite", w.start_time, "s");
        const std::size_t node = w.at == cable_end::start ? start_node_id() : end_node_id();
        for (const auto& m : point_masses_)
            require_parameter(m.node_id != node, "winch", "node", "free of point masses (the exit is a point in space)",
                              node);
        require_parameter(!loads_.loads_node(node), "winch", "node", "free of point forces and loads", node);
        const std::size_t element = w.at == cable_end::start ? 0 : mesh_.element_count() - 1;
        if (!(w.element_length > 0)) w.element_length = mesh_.element_length(element);
        winch_reference_ = w.at == cable_end::start ? mesh_.node_at(0).s : mesh_.nodes().back().s;
        lowest_paid_out_ = w.min_length - mesh_.length();
        if (w.tension)
            drive_ = tension_drive(*w.tension, w.max_rate, w.tension_tolerance, w.start_time);
        else
            drive_.reset();
        winch_ = std::move(w);
        rebuild();
    }
    bool has_winch() const { return winch_.has_value(); }
    /// The winch (has_winch() must be true).
    const winch<scalar>& winch_settings() const { return winch_.value(); }
    /// The index of the element at the winch (0, or the last element).
    std::size_t winch_element() const {
        return winch_settings().at == cable_end::start ? 0 : mesh_.element_count() - 1;
    }
    /// The id of the winch's node (the start or end node).
    std::size_t winch_node_id() const {
        return winch_settings().at == cable_end::start ? start_node_id() : end_node_id();
    }
    /// The paid-out length Int_{t_0}^t u [m] the rate (or a constant-tension winch's drive) gives, before
    /// min_length's stop.
    scalar paid_out_length(scalar t) const {
        if (drive_) return drive_->paid_out(t);
        return winch_settings().rate.integral(winch_settings().start_time, t);
    }
    /// True for a constant-tension winch (winch::tension; THEORY.md section 11.6).
    bool winch_holds_tension() const { return drive_.has_value(); }
    /// A constant-tension winch's drive (winch_holds_tension() must be true): its state for a checkpoint
    /// (aancf::state_bytes(cable.winch_drive()), aancf::load_state_bytes(cable.winch_drive(), ...)).
    const tension_drive& winch_drive() const { return drive_.value(); }
    tension_drive& winch_drive() {
        synced_time_ = std::numeric_limits<scalar>::quiet_NaN();  // a loaded state moves the winch end
        return drive_.value();
    }
    /// The exit's reaction on the cable, -Phi_q^T lambda on the winch node's position [N], at (t, q, lambda): the
    /// force the winch holds (its size is the winch's tension, THEORY.md section 11.3).
    space_vector winch_reaction(scalar t, const vector& q, const vector& lambda) const;

    // --- the step condition of a constant-tension winch (integrator/dae_problem.hpp; THEORY.md section 11.6) ----
    /// At the start of a step attempt from t of size h: the drive commits the step that ended at t.
    void begin_step_condition(scalar t, scalar h) const {
        if (!drive_) return;
        drive_->begin_step(t, h, lowest_paid_out_);
        synced_time_ = std::numeric_limits<scalar>::quiet_NaN();
    }
    /// After Newton converged the attempt to t_next: met if the winch holds its tension there (or runs at max_rate,
    /// or has stopped at min_length); adjusted if the drive changed its rate for the step (the winch end at t_next
    /// moves: Newton iterates again).
    step_condition_verdict step_condition(scalar t_next, scalar h, const vector& q, const vector& q_dot,
                                          const vector& lambda) const;
    /// True if min_length holds the model at t (the reel-in has stopped there).
    bool winch_stopped(scalar t) const {
        const winch<scalar>& w = winch_settings();
        const scalar free = winch_free_coordinate(t);
        return w.at == cable_end::start ? free > mesh_.nodes().back().s - w.min_length
                                        : free < mesh_.node_at(0).s + w.min_length;
    }
    /// True if min_length began or ceased to hold the model between t_from and t_to: the winch's rate jumps there
    /// (THEORY.md section 11.3), and simulation restarts the stepper (dae_problem.hpp). False without a winch.
    bool changes_abruptly(scalar t_from, scalar t_to) const {
        return winch_ && winch_stopped(t_from) != winch_stopped(t_to);
    }
    /// s_w(t): the material coordinate of the winch end at t [m] (THEORY.md section 11.3), held at min_length.
    scalar winch_coordinate(scalar t) const {
        const winch<scalar>& w = winch_settings();
        const scalar free = winch_free_coordinate(t);
        return w.at == cable_end::start ? std::min(free, mesh_.nodes().back().s - w.min_length)
                                        : std::max(free, mesh_.node_at(0).s + w.min_length);
    }
    /// u(t) and u'(t) [m/s, m/s^2]: the paid-out rate at t, 0 while min_length holds the model.
    std::pair<scalar, scalar> winch_rate(scalar t) const {
        if (winch_stopped(t)) return {scalar(0), scalar(0)};
        if (drive_) return {drive_->rate(t), drive_->rate_change(t)};
        const auto r = winch_settings().rate(t);
        return {r.value, r.rate};
    }
    /// The time at which the model's time-dependent geometry (the element at a winch) is evaluated. The members
    /// that take a time set it themselves (forces, constraints, ...); the others (mass_times, kinetic_energy,
    /// strain_energy, the configuration at s, ...) use the last one set: call set_time(t) before them to read a
    /// state at t. Without a winch nothing depends on it.
    void set_time(scalar t) const { sync_winch(t); }
    /// The material rates of q_dot at (t, q): q_dot, and at a winch's node q_dot + u T e (THEORY.md section
    /// 11.3), the velocity of the material there (q_dot is the node's own, the exit's).
    vector material_rates(scalar t, const vector& q, const vector& q_dot) const {
        vector v = q_dot;
        if (winch_) add_winch_transport(t, q, v);
        return v;
    }
    /// The material accelerations of q_ddot at (t, q, q_dot): q_ddot, and at the element at a winch q_ddot + 2 u T
    /// e_dot + (u' T + u^2 (T' + T T)) e (THEORY.md section 11.3).
    vector material_accelerations(scalar t, const vector& q, const vector& q_dot, const vector& q_ddot) const {
        vector a = q_ddot;
        if (!winch_) return a;
        const transport_coefficients c = winch_transport_coefficients(t);
        if (!c.moving) return a;
        const std::size_t i = winch_element();
        const typename Element::element_vector e = q.template segment<element_dofs>(node_dofs * i);
        const typename Element::element_vector e_dot = q_dot.template segment<element_dofs>(node_dofs * i);
        a.template segment<element_dofs>(node_dofs * i) +=
            apply_nodal<dim>(Eigen::Matrix<scalar, 4, 4>(2 * c.u * c.T), e_dot) + apply_nodal<dim>(c.C, e);
        return a;
    }
    /// The power that enters the model at the winch (THEORY.md section 11.3) [W]: what the material carries in,
    /// u (1/2 rhoA |v_w|^2 + w + rhoA g_potential) at the exit, and the work of the exit's reaction on the material
    /// that moves through it, at the state (t, q, q_dot, lambda); 0 without a winch. (The line loads' potentials
    /// at the exit are not counted.)
    scalar winch_power(scalar t, const vector& q, const vector& q_dot, const vector& lambda) const;

    const std::vector<any_point_load<scalar, dim>>& point_loads() const { return loads_.point_loads; }
    const std::vector<line_load_type>& line_loads() const { return loads_.line_loads; }
    std::vector<line_load_type>& line_loads() { return loads_.line_loads; }
    const std::vector<point_mass<scalar>>& point_masses() const { return point_masses_; }
    const std::vector<point_force_type>& point_forces() const { return loads_.point_forces; }
    const std::vector<distributed_load_type>& distributed_loads() const { return loads_.distributed_loads; }

    /// The factor on all external loads (gravity, point forces, distributed loads, line loads); 1 by default.
    scalar load_factor() const { return load_factor_; }
    void set_load_factor(scalar factor) {
        require_parameter(is_finite(factor), "cable_problem", "load_factor", "finite", factor);
        load_factor_ = factor;
    }
    /// True if a load makes the iteration matrix non-symmetric: a follower force, or a line load added as a
    /// type whose tangent is not declared symmetric (loads/line_load.hpp). The point loads added as types are
    /// taken as symmetric (a node's spring or buoy, the Hessian of its potential).
    bool has_follower_loads() const {
        for (const auto& f : loads_.point_forces)
            if (f.frame == force_frame::tangent) return true;
        for (const auto& load : loads_.line_loads)
            if (load.has_nonsymmetric_tangent()) return true;
        return winch_.has_value();  // the transport terms of the element at a winch (THEORY.md section 11.3)
    }

    /// True if a constraint, point mass, point force or point load is attached to the node (it must not be
    /// deleted).
    bool node_carries_attachment(std::size_t node_id) const {
        for (const auto& c : constraints_)
            if (std::find(c.node_ids.begin(), c.node_ids.end(), node_id) != c.node_ids.end()) return true;
        for (const auto& m : point_masses_)
            if (m.node_id == node_id) return true;
        return loads_.loads_node(node_id);
    }

    /// Replaces the mesh by `mesh` (a checkpoint's) and rebuilds every cache for it, as divide() and
    /// merge() do, so that the problem is the one that had this mesh. Throws std::invalid_argument, leaving
    /// the problem as it was, if a node that carries a constraint, point mass or point force is not in it,
    /// or if it spans another length.
    void restore_mesh(line_mesh<scalar> mesh) {
        const auto require_node = [&](std::size_t id, const std::string& what) {
            if (!mesh.index_of(id))
                throw std::invalid_argument("cable_problem::restore_mesh: node " + std::to_string(id) + " (" + what +
                                            ") is not in the restored mesh");
        };
        for (const auto& c : constraints_)
            for (std::size_t id : c.node_ids) require_node(id, "constraint " + c.name);
        for (const auto& m : point_masses_) require_node(m.node_id, "a point mass");
        for (const auto& f : loads_.point_forces) require_node(f.node_id, "a point force");
        for (const auto& load : loads_.point_loads) require_node(load.node_id(), "a point load");
        const bool start_fixed = !(winch_ && winch_->at == cable_end::start);
        const bool end_fixed = !(winch_ && winch_->at == cable_end::end);
        if ((start_fixed && mesh.node_at(0).s != mesh_.node_at(0).s) ||
            (end_fixed && mesh.nodes().back().s != mesh_.nodes().back().s))
            throw std::invalid_argument(
                "cable_problem::restore_mesh: the restored mesh spans [" + std::to_string(mesh.node_at(0).s) + ", " +
                std::to_string(mesh.nodes().back().s) + "] m, the cable [" + std::to_string(mesh_.node_at(0).s) + ", " +
                std::to_string(mesh_.nodes().back().s) + "] m");
        mesh_ = std::move(mesh);
        rebuild();
    }

    /// Divides element i at the fraction xi of its length (mesh and caches; the state is transferred
    /// separately, see state_transfer.hpp).
    mesh_change<scalar> divide(std::size_t i, scalar xi = scalar(0.5)) {
        auto change = mesh_.divide(i, xi);
        rebuild();
        return change;
    }
    /// Merges elements i and i + 1. Throws std::logic_error if their common node carries an attachment.
    mesh_change<scalar> merge(std::size_t i) {
        if (i + 1 < mesh_.node_count() && node_carries_attachment(mesh_.node_at(i + 1).id))
            throw std::logic_error("cable_problem::merge: node " + std::to_string(mesh_.node_at(i + 1).id) +
                                   " carries a constraint or load and cannot be deleted");
        auto change = mesh_.merge(i);
        rebuild();
        return change;
    }

    /// The straight, unstretched configuration r(s) = origin + s d (d normalised), r_x = d.
    vector straight_configuration(const space_vector& origin, const space_vector& direction) const {
        const space_vector d = direction.normalized();
        vector q(dofs());
        for (std::size_t j = 0; j < mesh_.node_count(); ++j) {
            q.template segment<dim>(node_dofs * j) = origin + mesh_.node_at(j).s * d;
            q.template segment<dim>(node_dofs * j + dim) = d;
        }
        return q;
    }

    // --- the configuration at a material coordinate, a node, the tip --------------------------------
    /// r(s) at material coordinate s in [0, length] [m].
    space_vector position(const vector& q, scalar s) const {
        const auto [i, x] = locate(s);
        return elements_[i].position(q.template segment<element_dofs>(node_dofs * i), x);
    }
    /// r_x(s), the slope [-] (its length is the stretch).
    space_vector slope(const vector& q, scalar s) const {
        const auto [i, x] = locate(s);
        return elements_[i].slope(q.template segment<element_dofs>(node_dofs * i), x);
    }
    /// The element's bending measure at s [1/m] (the Element's Curvature policy; a vector in space).
    auto curvature(const vector& q, scalar s) const {
        const auto [i, x] = locate(s);
        return elements_[i].curvature(q.template segment<element_dofs>(node_dofs * i), x);
    }
    /// The axial strain at s [-] (the Element's AxialStrain policy).
    scalar axial_strain(const vector& q, scalar s) const {
        const auto [i, x] = locate(s);
        return elements_[i].axial_strain_at(q.template segment<element_dofs>(node_dofs * i), x);
    }
    /// The elastic axial force EA eps at s [N], positive in tension.
    scalar axial_force(const vector& q, scalar s) const { return properties_.axial_stiffness() * axial_strain(q, s); }
    /// The elastic bending moment EI kappa at s [N m] (THEORY.md sections 1.4 and 7.1: a vector in space). Scaled in
    /// place: returning EI * kappa by `auto` in space returned an Eigen expression that referred to a temporary.
    auto bending_moment(const vector& q, scalar s) const {
        auto moment = curvature(q, s);
        moment *= properties_.bending_stiffness();
        return moment;
    }
    /// Position of the node with this id [m]; throws std::invalid_argument if it is not in the mesh.
    space_vector node_position(const vector& q, std::size_t node_id) const {
        check_size(q, "q");
        return q.template segment<dim>(node_dofs * node_index_or_throw(node_id, "node_position"));
    }
    /// Slope of the node with this id.
    space_vector node_slope(const vector& q, std::size_t node_id) const {
        check_size(q, "q");
        return q.template segment<dim>(node_dofs * node_index_or_throw(node_id, "node_slope") + dim);
    }
    /// Id of the first and the last node ("start" and "end" of a scenario).
    std::size_t start_node_id() const { return mesh_.node_at(0).id; }
    std::size_t end_node_id() const { return mesh_.nodes().back().id; }
    /// The node a scenario names: "start", "end", or the index of a node in the current mesh ("0", "6", ...).
    /// Throws std::invalid_argument naming the allowed values.
    std::size_t node_id_at(const std::string& where) const {
        if (where == "start") return start_node_id();
        if (where == "end") return end_node_id();
        const bool digits = !where.empty() && where.find_first_not_of("0123456789") == std::string::npos;
        if (digits && where.size() < 10 && std::stoul(where) < mesh_.node_count())
            return mesh_.node_at(std::stoul(where)).id;
        throw std::invalid_argument("cable_problem: node \"" + where +
                                    "\" is not \"start\", \"end\" or a node index in [0, " +
                                    std::to_string(mesh_.node_count() - 1) + "]");
    }
    /// Position of the end node (the tip) [m].
    space_vector tip_position(const vector& q) const { return node_position(q, end_node_id()); }

    // --- the problem interface -------------------------------------------------------------------
    Eigen::Index dofs() const { return static_cast<Eigen::Index>(node_dofs * mesh_.node_count()); }
    /// The largest change of the cable's position field per unit change of each coordinate [m per unit]: 1 for
    /// a position; (4/27) L for a slope, L the longer of the node's elements (max |S_2| = max |S_4| = 4/27 L on
    /// an element of length L). The HHT stepper measures Newton's corrections in this norm (hht_options::correction).
    vector coordinate_position_scales() const {
        vector scales = vector::Ones(dofs());
        const std::size_t nodes = mesh_.node_count();
        // the element at a winch counts with the longest it grows to (1.5 element_length, winch_mesh.hpp), so that
        // the scales do not change with time between mesh changes (a restart from a checkpoint finds them so)
        const auto length = [&](std::size_t i) {
            if (winch_ && i == winch_element()) return std::max(mesh_.element_length(i), 1.5 * winch_->element_length);
            return mesh_.element_length(i);
        };
        for (std::size_t j = 0; j < nodes; ++j) {
            scalar longest = 0;
            if (j > 0) longest = std::max(longest, length(j - 1));
            if (j + 1 < nodes) longest = std::max(longest, length(j));
            scales.template segment<dim>(static_cast<Eigen::Index>(node_dofs * j + dim))
                .setConstant(scalar(4) / 27 * longest);
        }
        return scales;
    }
    /// The turn T of the cable from q_from to q_to with which hht_index3 uses a kept iteration matrix S as T^-T S T^-1,
    /// correcting by T S^-1 T^T r (THEORY.md section 3.2, (3.2a)). Its parts, as `rotation_parameters` each (in the
    /// plane (cos, sin), in space (cos, k, 1 / (1 + cos)) with k = a x b / (|a| |b|)): R_j per node, the rotation that
    /// turns node j's slope a in q_from into its direction b in q_to (in space the least such rotation, about a x b);
    /// then Q_e per element e = (j, j + 1), the same for the sum of its two end slopes; then one entry per node, 1
    /// where the node is a root (the first node, and every node a constraint acts on) and 0 elsewhere. T turns each
    /// slope by its node's R_j and each element's relative position r_j+1 - r_j by its Q_e, from the root before it,
    /// which it turns by R_j (v_root = R_root w_root, v_j+1 = v_j + Q_e (w_j+1 - w_j)), so that a translation stays a
    /// translation: turning positions node by node too carried the old curvature into the relative positions of a
    /// smooth axial field, which the bending stiffness of elements short against the diameter resists (THEORY.md
    /// section 3.2). A rigid rotation Q of the whole cable gives T = diag(Q, ..., Q), orthogonal, and the objective
    /// elastic forces make T S T^T the matrix at q_to. A root a constraint acts on keeps R_j = I, so that T leaves its
    /// coordinates as they are (Phi_q T = Phi_q: the constraint rows S was factorised with stay those of the turned
    /// matrix, a pinned end's position stays fixed in x and y); a node or element whose slope reverses or vanishes
    /// keeps I too.
    static constexpr int rotation_parameters = dim == 2 ? 2 : 5;
    void node_rotations(const vector& q_from, const vector& q_to, vector& rotations) const {
        const Eigen::Index nodes = dofs() / node_dofs, P = rotation_parameters;
        rotations.resize(P * (2 * nodes - 1) + nodes);
        const sparse_matrix& constraints = constraint_rows_.pattern();  // m x n, by columns (the coordinates)
        static_assert(!sparse_matrix::IsRowMajor, "node_rotations reads the constraints' pattern by columns");
        const bool constrained = constraints.nonZeros() > 0;
        const bool readable = !constrained || (constraints.isCompressed() && constraints.cols() == dofs());
        const auto* column_starts = constraints.outerIndexPtr();
        const auto slope = [&](const vector& q, Eigen::Index j) {
            return q.template segment<dim>(node_dofs * j + dim);
        };
        for (Eigen::Index j = 0; j < nodes; ++j) {
            const bool held =
                !readable || (constrained && column_starts[node_dofs * (j + 1)] != column_starts[node_dofs * j]);
            rotations(P * (2 * nodes - 1) + j) = held || j == 0 ? 1 : 0;
            auto p = rotations.template segment<rotation_parameters>(P * j);
            if (held)
                identity_rotation(p);
            else
                least_rotation(slope(q_from, j), slope(q_to, j), p);
            if (j + 1 < nodes)
                least_rotation(slope(q_from, j) + slope(q_from, j + 1), slope(q_to, j) + slope(q_to, j + 1),
                               rotations.template segment<rotation_parameters>(P * (nodes + j)));
        }
    }
    /// v := T v, or T^T v with `transpose`, T given by node_rotations(). O(n): T's position part runs along the
    /// chain from each root, T^T's back from the end of each root's stretch.
    void rotate_as_nodes(const vector& rotations, vector& v, bool transpose) const {
        const Eigen::Index nodes = dofs() / node_dofs, P = rotation_parameters;
        const auto node_turn = [&](Eigen::Index j) { return rotations.template segment<rotation_parameters>(P * j); };
        const auto element_turn = [&](Eigen::Index e) {
            return rotations.template segment<rotation_parameters>(P * (nodes + e));
        };
        const auto is_root = [&](Eigen::Index j) { return rotations(P * (2 * nodes - 1) + j) != 0; };
        const auto position = [&](Eigen::Index j) { return v.template segment<dim>(node_dofs * j); };
        for (Eigen::Index j = 0; j < nodes; ++j) {
            auto g = v.template segment<dim>(node_dofs * j + dim);
            g = turned(node_turn(j), space_vector(g), transpose);
        }
        if (!transpose) {  // v_root = R_root w_root, v_j+1 = v_j + Q_e (w_j+1 - w_j)
            space_vector w_before = space_vector::Zero(), v_before = space_vector::Zero();
            for (Eigen::Index j = 0; j < nodes; ++j) {
                const space_vector w = position(j);
                position(j) = is_root(j) ? turned(node_turn(j), w, false)
                                         : space_vector(v_before + turned(element_turn(j - 1), w - w_before, false));
                w_before = w;
                v_before = position(j);
            }
        } else {
            // (T^T r)_j = Q_j-1^T (r_j + s_j) - Q_j^T s_j, s_j the sum of r over the nodes after j up to the next root
            space_vector after = space_vector::Zero();
            for (Eigen::Index j = nodes - 1; j >= 0; --j) {
                const space_vector through = position(j) + after;
                space_vector u =
                    is_root(j) ? turned(node_turn(j), through, true) : turned(element_turn(j - 1), through, true);
                if (j + 1 < nodes && !is_root(j + 1)) u -= turned(element_turn(j), after, true);
                position(j) = u;
                after = is_root(j) ? space_vector::Zero() : through;
            }
        }
    }
    /// The least rotation that turns direction a into direction b, as rotation_parameters into p (the identity where
    /// either vanishes or b points more than 120 degrees away from a).
    template <class Parameters>
    static void least_rotation(const space_vector& a, const space_vector& b, Parameters&& p) {
        identity_rotation(p);
        const scalar norms_squared = a.squaredNorm() * b.squaredNorm();
        if (!(norms_squared > 0)) return;
        const scalar inverse = 1 / std::sqrt(norms_squared), c = a.dot(b) * inverse;
        if (!(c > scalar(-0.5))) return;
        p(0) = c;
        if constexpr (dim == 2) {
            p(1) = (a.x() * b.y() - a.y() * b.x()) * inverse;
        } else {
            p.template segment<3>(1) = a.cross(b) * inverse;
            p(4) = 1 / (1 + c);
        }
    }
    /// The identity as rotation_parameters: c = 1, no axis (in space 1 / (1 + c) = 1/2).
    template <class Parameters>
    static void identity_rotation(Parameters&& p) {
        p.setZero();
        p(0) = 1;
        if constexpr (dim == 3) p(4) = scalar(0.5);
    }
    /// x turned by the rotation with parameters p (least_rotation), or by its transpose.
    template <class Parameters>
    static space_vector turned(const Parameters& p, const space_vector& x, bool transpose) {
        const scalar sign = transpose ? -1 : 1;
        if constexpr (dim == 2) {
            const scalar c = p(0), s = sign * p(1);
            return space_vector(c * x(0) - s * x(1), s * x(0) + c * x(1));
        } else {
            // Rodrigues with k = a x b / (|a||b|) (|k| = sin theta): R x = c x + k x x + k (k.x) / (1 + c)
            const space_vector k = sign * p.template segment<3>(1);
            return p(0) * x + k.cross(x) + k * (k.dot(x) * p(4));
        }
    }
    /// rotate_as_nodes() with the rotation node_rotations(q_from, q_to) makes.
    void rotate_as_nodes(const vector& q_from, const vector& q_to, vector& v, bool transpose) const {
        vector rotations;
        node_rotations(q_from, q_to, rotations);
        rotate_as_nodes(rotations, v, transpose);
    }
    Eigen::Index constraint_count() const { return constraint_rows_.rows(); }
    std::size_t topology_version() const { return mesh_.topology_version(); }
    /// The pattern of the iteration matrix: the chain of node_dofs x node_dofs node blocks, whole or
    /// (upper_triangle_only,
    /// for solvers that read only that) its upper triangle. Built on demand (the caller keeps it).
    sparse_matrix iteration_matrix_pattern(bool upper_triangle_only = false) const {
        return assembler_type::pattern(static_cast<Eigen::Index>(mesh_.node_count()), upper_triangle_only);
    }
    const sparse_matrix& constraint_jacobian_pattern() const { return constraint_rows_.pattern(); }
    /// True if a line load adds a mass (loads/line_load.hpp: mass(), the added mass of a fluid): the mass
    /// matrix is then M(q) = M_cable + Int S^T Ma(q) S ds (THEORY.md section 10.6), and the members that take q
    /// (mass_times(q, v, out), mass_matrix(q), kinetic_energy(q, q_dot), forces_and_iteration_matrix) include
    /// it. Without one they are the cable's (and point masses') constant M, computed as before.
    bool has_configuration_mass() const { return loads_.has_line_mass(); }
    /// The mass matrix of the cable and the point masses (whole, in the iteration matrix's pattern), built on
    /// demand; without the loads' mass (mass_matrix(q) has it).
    sparse_matrix mass_matrix() const {
        sparse_matrix M = iteration_matrix_pattern();
        add_mass(scalar(1), M);
        return M;
    }
    /// out = M v, element by element (M_e is rho A L/420 [...] (x) I_dim: a 4 x 4 block per direction), which
    /// is several times cheaper than a general sparse product.
    void mass_times(const vector& v, vector& out) const {
        check_size(v, "v");
        out.setZero(dofs());
        assembler_.add_element_mass_times(v, out);
        for (const auto& m : point_masses_) {
            const std::size_t j = *mesh_.index_of(m.node_id);
            out.template segment<dim>(node_dofs * j) += m.mass * v.template segment<dim>(node_dofs * j);
        }
    }
    /// M(q), with the loads' mass at q (the same as mass_matrix() without a load that has one).
    sparse_matrix mass_matrix(const vector& q) const {
        sparse_matrix M = mass_matrix();
        if (has_configuration_mass()) {
            check_size(q, "q");
            loads_.add_line_load_masses(mesh_, q, scalar(1), false, M);
        }
        return M;
    }
    /// out = M(q) v: mass_times(v, out) plus, where a load has a mass, Int S^T Ma(q) S ds v element by element.
    void mass_times(const vector& q, const vector& v, vector& out) const {
        mass_times(v, out);
        if (has_configuration_mass()) {
            check_size(q, "q");
            loads_.add_line_load_mass_times(mesh_, q, v, out);
        }
    }
    /// Q_g: gravity on the elements and point masses (constant per topology).
    const vector& gravity_force() const { return loads_.gravity_force; }

    /// Q = load_factor (Q_g + distributed loads + point forces + line loads) + elastic + Kelvin-Voigt forces at
    /// (t, q, q_dot).
    /// With damping_power, also the Kelvin-Voigt power -q_dot^T Q_d of the same evaluation (as
    /// damping_power(q, q_dot)) [W].
    void forces(scalar t, const vector& q, const vector& q_dot, vector& Q, scalar* damping_power = nullptr) const;

    /// Q as in forces(), and A = c_M M(q) + c_D D + c_K K with D = -dQ/dq_dot, K = -dQ/dq (follower loads' load
    /// stiffness and the line loads' stiffness and damping included; M(q) with the loads' mass, without the
    /// derivative of M(q) q_dd with respect to q: THEORY.md section 10.6), refilled in place in a matrix that has
    /// iteration_matrix_pattern(). With `symmetric`
    /// the element tangents are replaced by their symmetric parts (for Cholesky solvers; the non-symmetric
    /// part is the small Kelvin-Voigt term EA C deps (d2eps e_dot)^T, so Newton stays fast), and so is the
    /// load stiffness of follower forces (which then costs Newton its quadratic convergence).
    /// A may have the whole pattern or its upper triangle (iteration_matrix_pattern(true)), which is filled
    /// with the symmetric part whatever `symmetric` says.
    void forces_and_iteration_matrix(scalar t, const vector& q, const vector& q_dot, scalar c_M, scalar c_D, scalar c_K,
                                     bool symmetric, vector& Q, sparse_matrix& A,
                                     scalar* damping_power = nullptr) const;

    /// Phi(q, t) and Phi_q (refilled in a matrix with constraint_jacobian_pattern()).
    void constraints(scalar t, const vector& q, vector& phi, sparse_matrix& jacobian) const {
        check_size(q, "q");
        if (jacobian.cols() != dofs())
            throw std::invalid_argument("cable_problem: constraint Jacobian does not have the current pattern");
        constraint_rows_.evaluate(constraints_, t, q, phi, jacobian);
    }

    /// gamma with Phi_q q_dd = gamma: -(Phi_q q_dot)_q q_dot - 2 Phi_qt q_dot - Phi_tt.
    void constraint_acceleration_rhs(scalar t, const vector& q, const vector& q_dot, vector& gamma) const {
        check_size(q, "q");
        check_size(q_dot, "q_dot");
        constraint_rows_.acceleration_rhs(constraints_, t, q, q_dot, gamma);
    }

    // --- model validation (model_check.hpp) -------------------------------------------------------------
    /// Checks the model before a run at (t, q) and throws std::invalid_argument saying what is wrong (a
    /// constraint's shapes, dependent or violated constraints, a slack pure cable for a static solve; see
    /// aancf::check_model).
    void check_model(scalar t, const vector& q, model_purpose purpose = model_purpose::dynamic,
                     const model_check_options& options = {}) const;

    // --- energies and momenta (observables.hpp; THEORY.md section 2) ----------------------------------------
    /// T = q_dot^T M q_dot / 2 with the cable's and point masses' M (without the loads' mass).
    scalar kinetic_energy(const vector& q_dot) const { return aancf::kinetic_energy(*this, q_dot); }
    /// T = q_dot^T M(q) q_dot / 2, with the loads' mass at q (THEORY.md section 10.6).
    /// With a winch, of the material rates (material_rates at the time last set).
    scalar kinetic_energy(const vector& q, const vector& q_dot) const {
        if (winch_) return aancf::kinetic_energy(*this, q, material_rates(synced_time_, q, q_dot));
        return aancf::kinetic_energy(*this, q, q_dot);
    }
    scalar strain_energy(const vector& q) const;
    /// V = -Q_g^T q: zero at y = 0 for gravity along -y (zero without gravity; at load factor 1, as dynamics runs).
    scalar gravity_potential(const vector& q) const { return aancf::gravity_potential(*this, q); }
    /// -q_dot^T Q_d >= 0, the power the Kelvin-Voigt damping dissipates [W].
    scalar damping_power(const vector& q, const vector& q_dot) const;
    space_vector linear_momentum(const vector& q_dot) const { return aancf::linear_momentum(*this, q_dot); }
    auto angular_momentum(const vector& q, const vector& q_dot, const space_vector& origin) const {
        return aancf::angular_momentum(*this, q, q_dot, origin);
    }
    /// Total mass of cable and point masses [kg].
    scalar total_mass() const { return aancf::total_mass(*this); }
    /// The energy terms of the loads added as types (THEORY.md section 2.4): whether there are any, their
    /// potential Int V ds + sum V_p [J] (buoyancy, a seabed's spring, a node's spring) and the power they
    /// dissipate [W] (drag, a seabed's damping and friction, and P_m of a configuration-dependent mass,
    /// THEORY.md section 10.6); at load factor 1, as dynamics runs.
    bool has_added_loads() const { return !loads_.line_loads.empty() || !loads_.point_loads.empty(); }
    /// (With a winch, the potential and powers are those of the state at t and of the material rates.)
    scalar added_load_potential(scalar t, const vector& q) const {
        return aancf::line_load_potential(*this, t, q) + aancf::point_load_potential(*this, t, q);
    }
    scalar added_load_power(scalar t, const vector& q, const vector& q_dot) const {
        scalar power = 0;
        sync_winch(t);
        const vector& rates = winch_ ? material_rates(t, q, q_dot) : q_dot;
        for (const auto& load : loads_.line_loads) {
            if (load.has_dissipation()) power += load.dissipated_power(mesh_, t, q, rates);
            if (load.has_mass()) power += load.mass_power(mesh_, q, rates);  // -1/2 q_dot^T M_dot q_dot (10.6)
        }
        return power;
    }

    /// The assembly of the chain (pattern, scatter, the elements' shared mass blocks).
    const assembler_type& assembler() const { return assembler_; }
    /// Throws std::invalid_argument unless v has dofs() entries (`name` says which vector it is).
    void check_size(const vector& v, const char* name) const {
        if (v.size() != dofs())
            throw std::invalid_argument(std::string("cable_problem: ") + name + " has size " +
                                        std::to_string(v.size()) + ", expected " + std::to_string(dofs()));
    }

private:
    std::size_t node_index_or_throw(std::size_t id, const char* who) const {
        const auto index = mesh_.index_of(id);
        if (!index)
            throw std::invalid_argument(std::string("cable_problem: ") + who + " names node id " + std::to_string(id) +
                                        ", which is not in the mesh");
        return *index;
    }

    /// The element that holds material coordinate s and the local coordinate there; throws naming s if it is
    /// outside the cable.
    std::pair<std::size_t, scalar> locate(scalar s) const {
        const scalar s0 = mesh_.node_at(0).s, s1 = mesh_.nodes().back().s;
        if (!(s >= s0 && s <= s1)) {
            std::ostringstream message;
            message.precision(17);
            message << "cable_problem: material coordinate s = " << s << " m is outside the cable [" << s0 << ", " << s1
                    << "] m";
            throw std::invalid_argument(message.str());
        }
        const std::size_t i = mesh_.element_containing(s);
        return {i, s - mesh_.element_start(i)};
    }

    /// s_w(t) before min_length's stop.
    scalar winch_free_coordinate(scalar t) const {
        const scalar paid = paid_out_length(t);
        return winch_settings().at == cable_end::start ? winch_reference_ - paid : winch_reference_ + paid;
    }
    /// Moves the winch end to s_w(t) and remakes the element at it (its length, mass block, the dead loads'
    /// consistent forces), if t is not the time already set. Throws std::invalid_argument if the element at the
    /// winch would have no length left (a reel-in faster than the mesh merges).
    void sync_winch(scalar t) const {
        if (!winch_ || t == synced_time_) return;
        const bool at_start = winch_->at == cable_end::start;
        const scalar s = winch_coordinate(t);
        const std::size_t element = winch_element();
        const scalar neighbour = at_start ? mesh_.node_at(1).s : mesh_.node_at(mesh_.node_count() - 2).s;
        if (!(at_start ? s < neighbour : s > neighbour))
            throw std::invalid_argument(
                "cable_problem: at t = " + std::to_string(t) + " s the winch has reeled in the whole element at it (" +
                "s_w = " + std::to_string(s) + " m, its other node at " + std::to_string(neighbour) +
                " m): the reel-in is faster than one element per step; take shorter steps");
        synced_time_ = t;
        if (s == (at_start ? mesh_.node_at(0).s : mesh_.nodes().back().s)) return;
        mesh_.move_end(at_start, s);
        elements_[element].set_length(mesh_.element_length(element));
        assembler_.set_own_element_mass_matrix(element, elements_[element].mass_matrix());
        loads_.rebuild(mesh_, elements_, gravity_on_cable(), point_masses_);
    }
    /// Phi_q^T lambda at (t, q, lambda), into a scratch vector kept for the next call.
    const vector& constraint_forces(scalar t, const vector& q, const vector& lambda) const {
        constraint_rows_.evaluate(constraints_, t, q, constraint_values_, constraint_jacobian_);
        constraint_forces_.noalias() = constraint_jacobian_.transpose() * lambda;
        return constraint_forces_;
    }
    /// u, T and C = u' T + u^2 (T' + T T) of the element at the winch at t (THEORY.md section 11.3); `moving` false
    /// (and T, C unset) while u = u' = 0.
    struct transport_coefficients {
        bool moving = false;
        scalar u = 0;
        Eigen::Matrix<scalar, 4, 4> T, C;
    };
    transport_coefficients winch_transport_coefficients(scalar t) const {
        sync_winch(t);
        transport_coefficients c;
        const auto [u, u_rate] = winch_rate(t);
        if (u == scalar(0) && u_rate == scalar(0)) return c;
        const scalar L = mesh_.element_length(winch_element());
        c.moving = true;
        c.u = u;
        c.T = winch_transport<scalar>(winch_->at, L);
        c.C = u_rate * c.T + u * u * (winch_transport_derivative<scalar>(winch_->at, L) + c.T * c.T);
        return c;
    }
    /// v += u T e at the winch's node (v the rates, e the element at the winch; THEORY.md section 11.3).
    void add_winch_transport(scalar t, const vector& q, vector& v) const {
        sync_winch(t);
        const std::size_t i = winch_element();
        const scalar u = winch_rate(t).first;
        if (u == scalar(0)) return;
        const auto T = winch_transport<scalar>(winch_->at, mesh_.element_length(i));
        const typename Element::element_vector e = q.template segment<element_dofs>(node_dofs * i);
        v.template segment<element_dofs>(node_dofs * i) += u * apply_nodal<dim>(T, e);
    }
    /// Q += -M_e (2 u T e_dot + (u' T + u^2 (T' + T T)) e) on the element at the winch, the transport part of its
    /// material acceleration (THEORY.md section 11.3); with Ae, Ae += c_D 2 u M_e T + c_K M_e (u' T + u^2 (T' + T T)),
    /// its tangent.
    void add_winch_inertia(scalar t, const vector& q, const vector& q_dot, vector& Q, scalar c_D = 0, scalar c_K = 0,
                           typename Element::element_matrix* Ae = nullptr) const;

    static void check_gravity(const space_vector& g) {
        require_parameter(is_finite(g(0)), "cable_problem", "gravity x", "finite", g(0), "m/s^2");
        require_parameter(is_finite(g(1)), "cable_problem", "gravity y", "finite", g(1), "m/s^2");
        if constexpr (dim == 3)
            require_parameter(is_finite(g(2)), "cable_problem", "gravity z", "finite", g(2), "m/s^2");
    }

    Eigen::Index full_nonzeros() const {
        return assembler_type::full_nonzeros(static_cast<Eigen::Index>(mesh_.node_count()));
    }
    Eigen::Index upper_nonzeros() const {
        return assembler_type::upper_nonzeros(static_cast<Eigen::Index>(mesh_.node_count()));
    }
    void add_point_masses(scalar c_M, sparse_matrix& A) const {
        for (const auto& m : point_masses_) assembler_type::add_point_mass(*mesh_.index_of(m.node_id), c_M, m.mass, A);
    }
    /// A += c_M M in a chain pattern (whole or upper).
    void add_mass(scalar c_M, sparse_matrix& A) const {
        assembler_.template add_element_masses<typename Element::element_matrix>(c_M, A.nonZeros() == upper_nonzeros(),
                                                                                 A);
        add_point_masses(c_M, A);
    }

    /// Rebuilds elements, pattern, scatter maps, mass matrix, gravity and constraint rows for the current mesh.
    void rebuild() {
        const Eigen::Index n = dofs();
        elements_.clear();
        for (std::size_t i = 0; i < mesh_.element_count(); ++i)
            elements_.emplace_back(mesh_.element_length(i), properties_, orders_);

        // mass blocks (the iteration matrix's chain pattern is built on demand)
        assembler_.clear_masses();
        for (const auto& element : elements_) assembler_.add_element_mass_matrix(element.mass_matrix());
        if (winch_) assembler_.set_own_element_mass_matrix(winch_element(), elements_[winch_element()].mass_matrix());
        synced_time_ = std::numeric_limits<scalar>::quiet_NaN();  // the mesh's winch end is the time's again
        loads_.rebuild(mesh_, elements_, gravity_on_cable(), point_masses_);
        constraint_rows_.rebuild(constraints_, n,
                                 [this](std::size_t id, const char* name) { return node_index_or_throw(id, name); });
        constraint_jacobian_ = constraint_rows_.pattern();
    }

    // The mesh and the caches of its elements and loads are mutable for a winch alone: the element at it has the
    // length of the time last set (sync_winch), which the const members that take a time set.
    mutable line_mesh<scalar> mesh_;
    cable_properties<scalar> properties_;
    quadrature_orders orders_;
    space_vector gravity_;
    std::vector<node_constraint<scalar>> constraints_;
    std::vector<point_mass<scalar>> point_masses_;
    mutable loads_type loads_;  ///< the external loads (but the point masses' mass) and their caches per mesh
    scalar load_factor_ = 1;

    // caches of the current topology (rebuild())
    mutable std::vector<Element> elements_;
    mutable assembler_type assembler_;  ///< the elements' shared mass blocks
    std::optional<winch<scalar>> winch_;
    scalar winch_reference_ = 0;  ///< s_w at the winch's start_time [m]
    scalar lowest_paid_out_ = 0;  ///< the paid-out length at which the model holds min_length [m] (negative)
    mutable std::optional<tension_drive> drive_;  ///< a constant-tension winch's (step_condition moves it on)
    mutable scalar synced_time_ = std::numeric_limits<scalar>::quiet_NaN();  ///< the time the winch end is at
    constraint_rows<scalar, node_dofs> constraint_rows_;
    // scratch of the winch's reaction (constraint_forces), kept from step to step
    mutable sparse_matrix constraint_jacobian_;  ///< of the constraint rows' pattern (rebuild())
    mutable vector constraint_values_, constraint_forces_;
};

}  // namespace aancf

#include "aancf/assembly/cable_problem_kernels.hpp"

namespace aancf {

/// The element types of cable_problem's compiled instances (the library aancf_instances, instances/), as
/// X(axial strain, curvature), each in 2D and 3D: the default element, and the programs' other three pairs of
/// strain measures (examples/common/run_loop.hpp).
#define AANCF_DEFAULT_CABLE_MEASURES(X) X(green_lagrange_strain, geometric_curvature)
#define AANCF_OTHER_CABLE_MEASURES(X)            \
    X(green_lagrange_strain, material_curvature) \
    X(engineering_strain, geometric_curvature)   \
    X(engineering_strain, material_curvature)

// Code linked to aancf_instances (the tests and programs of this project) uses its compiled members instead
// of instantiating them in every file: AANCF_COMPILED_INSTANCES = 1 for the default element's, 2 for all
// eight. A header-only user defines nothing and instantiates what it uses, as before.
#ifdef AANCF_COMPILED_INSTANCES
#define AANCF_EXTERN_CABLE_PROBLEM(Axial, Curvature)                                      \
    extern template class cable_problem<ancf_cable_element<double, Axial, Curvature, 2>>; \
    extern template class cable_problem<ancf_cable_element<double, Axial, Curvature, 3>>;
AANCF_DEFAULT_CABLE_MEASURES(AANCF_EXTERN_CABLE_PROBLEM)
#if AANCF_COMPILED_INSTANCES >= 2
AANCF_OTHER_CABLE_MEASURES(AANCF_EXTERN_CABLE_PROBLEM)
#endif
#undef AANCF_EXTERN_CABLE_PROBLEM
#endif

}  // namespace aancf

#pragma once
/// @file cable_problem.hpp
/// A chain of ANCF cable elements with supports and loads, assembled as the constrained dynamic
/// problem M q_dd + Phi_q^T lambda = Q(q, q_dot, t), Phi(q, t) = 0 (THEORY.md section 2).
///
/// This is the interface an integrator or an analysis sees (the HHT stepper knows nothing else):
///   dofs(), constraint_count(), topology_version()
///   iteration_matrix_pattern(upper_triangle_only), constraint_jacobian_pattern()  -- sparsity, fixed per topology
///   forces(t, q, q_dot, Q), mass_times(v, out), mass_matrix()
///   forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, symmetric, Q, A)   -- A = c_M M + c_D D + c_K K
///   constraints(t, q, Phi, Phi_q), constraint_acceleration_rhs(t, q, q_dot, gamma)
///   check_model(t, q, purpose)                                    -- model validation before a run
///   coordinate_position_scales()                                  -- how far each coordinate moves the cable
///   load_factor(), set_load_factor(f)                             -- what the static solver steps
///
/// Node j's coordinates [r_j; r_x,j] are q(n j .. n j + n - 1), n = node_dofs = 2 dim (4 for the planar cable,
/// 6 for the spatial one, docs/SPATIAL.md), nodes ordered along the cable, so element i reads the contiguous
/// q(n i .. n i + 2n - 1) and the iteration matrix is block tridiagonal in n x n node blocks.
/// Its pattern is that chain (all of it, or its upper triangle for symmetric solvers), so the scatter of
/// an element's 8 x 8 block is computed from the column starts (no map is stored); each Newton iteration
/// refills values in place.
///
/// Q = Q_internal(q, q_dot) + load_factor * Q_external(q, t): the external part is gravity (on the cable and
/// the point masses), point forces (dead or follower) and distributed loads; the load factor is 1 unless a
/// static solver steps it.
///
/// The Element (a policy) must provide, as ancf_cable_element does (checked at compile time):
///   scalar_type, vector8, matrix8; a constructor Element(length, cable_properties<scalar_type>, quadrature_orders);
///   mass_matrix() -> matrix8, gravity_force(vector2 g) -> vector8, optionally `dimension` (2 or 3; 2 if absent),
///   internal_forces(e, e_dot, vector8& Q), internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Q, matrix8& A),
///   strain_energy(e), damping_power(e, e_dot), position/slope/curvature/axial_strain_at(e, x), bending_angle(e)
/// (e, e_dot: 8-vectors of the element's nodal coordinates; x in [0, length] its material coordinate).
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
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/QR>
#include <sstream>
#include <type_traits>
#include <utility>

#include "aancf/element/ancf_cable.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/mesh/line_mesh.hpp"
#include "aancf/model/cable_properties.hpp"
#include "aancf/model/constraints.hpp"
#include "aancf/model/loads.hpp"

namespace aancf {

namespace detail {
/// Element::dimension, or 2 for an element that does not say.
template <class Element, class = void>
struct element_dimension : std::integral_constant<int, 2> {};
template <class Element>
struct element_dimension<Element, std::void_t<decltype(Element::dimension)>>
    : std::integral_constant<int, Element::dimension> {};

/// Whether the element has internal_forces_and_symmetric_tangent (the upper triangle of the symmetric
/// tangent only, for symmetric solvers); other elements are symmetrised from the combined tangent.
template <class Element, class = void>
struct has_symmetric_tangent : std::false_type {};
template <class Element>
struct has_symmetric_tangent<
    Element, std::void_t<decltype(std::declval<const Element&>().internal_forces_and_symmetric_tangent(
                 std::declval<const typename Element::vector8&>(), std::declval<const typename Element::vector8&>(),
                 typename Element::scalar_type(), typename Element::scalar_type(),
                 std::declval<typename Element::vector8&>(), std::declval<typename Element::matrix8&>(),
                 static_cast<typename Element::scalar_type*>(nullptr)))>> : std::true_type {};
template <class E, class = void>
struct is_cable_element : std::false_type {};
template <class E>
struct is_cable_element<
    E, std::void_t<typename E::scalar_type, typename E::vector8, typename E::matrix8,
                   decltype(E(std::declval<typename E::scalar_type>(),
                              std::declval<const cable_properties<typename E::scalar_type>&>(),
                              std::declval<quadrature_orders>())),
                   decltype(std::declval<typename E::matrix8&>() = std::declval<const E&>().mass_matrix()),
                   decltype(std::declval<typename E::vector8&>() = std::declval<const E&>().gravity_force(
                                std::declval<Eigen::Matrix<typename E::scalar_type, element_dimension<E>::value, 1>>())),
                   decltype(std::declval<const E&>().internal_forces(std::declval<const typename E::vector8&>(),
                                                                     std::declval<const typename E::vector8&>(),
                                                                     std::declval<typename E::vector8&>())),
                   decltype(std::declval<const E&>().internal_forces_and_combined_tangent(
                       std::declval<const typename E::vector8&>(), std::declval<const typename E::vector8&>(),
                       std::declval<typename E::scalar_type>(), std::declval<typename E::scalar_type>(),
                       std::declval<typename E::vector8&>(), std::declval<typename E::matrix8&>())),
                   decltype(std::declval<const E&>().strain_energy(std::declval<const typename E::vector8&>())),
                   decltype(std::declval<const E&>().damping_power(std::declval<const typename E::vector8&>(),
                                                                   std::declval<const typename E::vector8&>())),
                   decltype(std::declval<const E&>().position(std::declval<const typename E::vector8&>(),
                                                              std::declval<typename E::scalar_type>())),
                   decltype(std::declval<const E&>().slope(std::declval<const typename E::vector8&>(),
                                                           std::declval<typename E::scalar_type>())),
                   decltype(std::declval<const E&>().curvature(std::declval<const typename E::vector8&>(),
                                                               std::declval<typename E::scalar_type>())),
                   decltype(std::declval<const E&>().axial_strain_at(std::declval<const typename E::vector8&>(),
                                                                     std::declval<typename E::scalar_type>())),
                   decltype(std::declval<const E&>().bending_angle(std::declval<const typename E::vector8&>()))>>
    : std::true_type {};
}  // namespace detail

/// What check_model() checks for: any run, or a static solve (which also needs a stiffness matrix that is
/// not singular at the start: a pure cable, EI = 0, must be in tension there).
enum class model_purpose { dynamic, static_equilibrium };

/// Tolerances of cable_problem::check_model.
struct model_check_options {
    /// The start must satisfy each constraint to |Phi_i| <= this, in the constraint's units (m for positions,
    /// - for slopes): a nanometre, far above the round-off of coordinates of O(1-100 m) (~1e-14 m) and far below
    /// any offset that means something; a larger violation would be removed by a jolt in the first step.
    double constraint_tolerance = 1e-9;
    /// Rows of Phi_q, each scaled to unit length, are dependent when a singular value of the stack falls below
    /// this (supports give O(1) rows, so their rank is exact to ~1e-16).
    double rank_tolerance = 1e-10;
};

template <class Element = ancf_cable_element<double>>
class cable_problem {
    static_assert(detail::is_cable_element<Element>::value,
                  "cable_problem<Element>: Element must provide what ancf_cable_element does (scalar_type, vector8, "
                  "matrix8, Element(length, cable_properties, quadrature_orders), mass_matrix(), gravity_force(g), "
                  "internal_forces(e, e_dot, Q), internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Q, A), "
                  "strain_energy(e), damping_power(e, e_dot), position/slope/curvature/axial_strain_at(e, x), "
                  "bending_angle(e)); see the list in cable_problem.hpp");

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
    using vector2 = space_vector;  ///< the planar name, kept
    using point_force_type = point_force<scalar, dim>;
    using distributed_load_type = distributed_load<scalar, dim>;
    using sparse_matrix = Eigen::SparseMatrix<scalar>;

    /// A cable on `mesh` with uniform `properties`; gravity [m/s^2], a vector, none by default (a program
    /// sets it from its input, e.g. {0, -9.81}; set_gravity() changes it later).
    cable_problem(line_mesh<scalar> mesh, const cable_properties<scalar>& properties, quadrature_orders orders = {},
                  const vector2& gravity = vector2::Zero())
        : mesh_(std::move(mesh)), properties_(properties), orders_(orders) {
        properties_.validate();
        check_gravity(gravity);
        gravity_ = gravity;
        rebuild();
    }

    /// Sets the gravitational acceleration [m/s^2] (each component finite); rebuilds the gravity force.
    void set_gravity(const vector2& gravity) {
        check_gravity(gravity);
        gravity_ = gravity;
        rebuild();
    }

    // --- the model -------------------------------------------------------------------------------
    const line_mesh<scalar>& mesh() const { return mesh_; }
    const cable_properties<scalar>& properties() const { return properties_; }
    quadrature_orders orders() const { return orders_; }
    const vector2& gravity() const { return gravity_; }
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
        point_forces_.push_back(std::move(force));
    }
    /// Adds a distributed load on [start, end] (0 <= start < end; end clipped to the cable's length).
    void add_distributed_load(distributed_load_type load) {
        require_parameter(is_finite(load.intensity.norm()), "distributed_load", "intensity", "finite",
                          load.intensity.norm(), "N/m");
        const scalar s0 = mesh_.node_at(0).s, s1 = mesh_.nodes().back().s;
        require_parameter(is_finite(load.start) && load.start >= s0 && load.start < s1, "distributed_load", "start",
                          "in [0, length) of the cable", load.start, "m");
        require_parameter(!(load.end <= load.start) && !(load.end != load.end), "distributed_load", "end",
                          "greater than start", load.end, "m");
        if (load.end > s1) load.end = s1;
        distributed_loads_.push_back(std::move(load));
        rebuild();
    }
    const std::vector<point_mass<scalar>>& point_masses() const { return point_masses_; }
    const std::vector<point_force_type>& point_forces() const { return point_forces_; }
    const std::vector<distributed_load_type>& distributed_loads() const { return distributed_loads_; }

    /// The factor on all external loads (gravity, point forces, distributed loads); 1 by default.
    scalar load_factor() const { return load_factor_; }
    void set_load_factor(scalar factor) {
        require_parameter(is_finite(factor), "cable_problem", "load_factor", "finite", factor);
        load_factor_ = factor;
    }
    /// True if a follower force makes the iteration matrix non-symmetric.
    bool has_follower_loads() const {
        for (const auto& f : point_forces_)
            if (f.frame == force_frame::tangent) return true;
        return false;
    }

    /// True if a constraint, point mass or point force is attached to the node (it must not be deleted).
    bool node_carries_attachment(std::size_t node_id) const {
        for (const auto& c : constraints_)
            if (std::find(c.node_ids.begin(), c.node_ids.end(), node_id) != c.node_ids.end()) return true;
        for (const auto& m : point_masses_)
            if (m.node_id == node_id) return true;
        for (const auto& f : point_forces_)
            if (f.node_id == node_id) return true;
        return false;
    }

    /// Replaces the mesh by `mesh` (a checkpoint's, issue 11) and rebuilds every cache for it, as divide() and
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
        for (const auto& f : point_forces_) require_node(f.node_id, "a point force");
        if (mesh.node_at(0).s != mesh_.node_at(0).s || mesh.nodes().back().s != mesh_.nodes().back().s)
            throw std::invalid_argument("cable_problem::restore_mesh: the restored mesh spans [" +
                                        std::to_string(mesh.node_at(0).s) + ", " + std::to_string(mesh.nodes().back().s) +
                                        "] m, the cable [" + std::to_string(mesh_.node_at(0).s) + ", " +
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
    vector straight_configuration(const vector2& origin, const vector2& direction) const {
        const vector2 d = direction.normalized();
        vector q(dofs());
        for (std::size_t j = 0; j < mesh_.node_count(); ++j) {
            q.template segment<dim>(node_dofs * j) = origin + mesh_.node_at(j).s * d;
            q.template segment<dim>(node_dofs * j + dim) = d;
        }
        return q;
    }

    // --- the configuration at a material coordinate, a node, the tip --------------------------------
    /// r(s) at material coordinate s in [0, length] [m].
    vector2 position(const vector& q, scalar s) const {
        const auto [i, x] = locate(s);
        return elements_[i].position(q.template segment<element_dofs>(node_dofs * i), x);
    }
    /// r_x(s), the slope [-] (its length is the stretch).
    vector2 slope(const vector& q, scalar s) const {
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
    /// The elastic bending moment EI kappa at s [N m] (a vector in space).
    auto bending_moment(const vector& q, scalar s) const {
        return properties_.bending_stiffness() * curvature(q, s);
    }
    /// Position of the node with this id [m]; throws std::invalid_argument if it is not in the mesh.
    vector2 node_position(const vector& q, std::size_t node_id) const {
        check_size(q, "q");
        return q.template segment<dim>(node_dofs * node_index_or_throw(node_id, "node_position"));
    }
    /// Slope of the node with this id.
    vector2 node_slope(const vector& q, std::size_t node_id) const {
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
        if (digits && where.size() < 10 && std::stoul(where) < mesh_.node_count()) return mesh_.node_at(std::stoul(where)).id;
        throw std::invalid_argument("cable_problem: node \"" + where + "\" is not \"start\", \"end\" or a node index in [0, " +
                                    std::to_string(mesh_.node_count() - 1) + "]");
    }
    /// Position of the end node (the tip) [m].
    vector2 tip_position(const vector& q) const { return node_position(q, end_node_id()); }

    // --- the problem interface -------------------------------------------------------------------
    Eigen::Index dofs() const { return static_cast<Eigen::Index>(node_dofs * mesh_.node_count()); }
    /// The largest change of the cable's position field per unit change of each coordinate [m per unit]: 1 for
    /// a position; (4/27) L for a slope, L the longer of the node's elements (max |S_2| = max |S_4| = 4/27 L on
    /// an element of length L). The HHT stepper measures Newton's corrections in this norm (hht_options::correction).
    vector coordinate_position_scales() const {
        vector scales = vector::Ones(dofs());
        const std::size_t nodes = mesh_.node_count();
        for (std::size_t j = 0; j < nodes; ++j) {
            scalar longest = 0;
            if (j > 0) longest = std::max(longest, mesh_.element_length(j - 1));
            if (j + 1 < nodes) longest = std::max(longest, mesh_.element_length(j));
            scales.template segment<dim>(static_cast<Eigen::Index>(node_dofs * j + dim)).setConstant(scalar(4) / 27 * longest);
        }
        return scales;
    }
    Eigen::Index constraint_count() const { return constraint_rows_; }
    std::size_t topology_version() const { return mesh_.topology_version(); }
    /// The pattern of the iteration matrix: the chain of node_dofs x node_dofs node blocks, whole or (upper_triangle_only,
    /// for solvers that read only that) its upper triangle. Built on demand (the caller keeps it).
    sparse_matrix iteration_matrix_pattern(bool upper_triangle_only = false) const {
        const Eigen::Index n = dofs();
        sparse_matrix pattern(n, n);
        pattern.reserve(upper_triangle_only ? upper_nonzeros() : full_nonzeros());
        // column by column: the rows of the previous, own and (full only) next node, ascending
        std::vector<typename sparse_matrix::StorageIndex> outer(static_cast<std::size_t>(n + 1), 0);
        for (Eigen::Index col = 0; col < n; ++col) {
            const Eigen::Index first = column_first_row(col);
            const Eigen::Index last =
                upper_triangle_only ? col : std::min(n - 1, node_dofs * (col / node_dofs) + 2 * node_dofs - 1);
            outer[static_cast<std::size_t>(col + 1)] =
                outer[static_cast<std::size_t>(col)] + static_cast<typename sparse_matrix::StorageIndex>(last - first + 1);
        }
        pattern.resizeNonZeros(outer.back());
        std::copy(outer.begin(), outer.end(), pattern.outerIndexPtr());
        for (Eigen::Index col = 0; col < n; ++col)
            for (auto k = outer[static_cast<std::size_t>(col)]; k < outer[static_cast<std::size_t>(col + 1)]; ++k) {
                pattern.innerIndexPtr()[k] =
                    static_cast<typename sparse_matrix::StorageIndex>(column_first_row(col) + (k - outer[static_cast<std::size_t>(col)]));
                pattern.valuePtr()[k] = scalar(0);
            }
        return pattern;
    }
    const sparse_matrix& constraint_jacobian_pattern() const { return constraint_pattern_; }
    /// The mass matrix (whole, in the iteration matrix's pattern), built on demand.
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
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            const Eigen::Map<const Eigen::Matrix<scalar, dim, 4>> nodal(v.data() + node_dofs * i);
            Eigen::Map<Eigen::Matrix<scalar, dim, 4>> result(out.data() + node_dofs * i);
            result.noalias() += nodal * element_mass_block(i);  // (M_e (x) I2) e = E m_e (m_e symmetric)
        }
        for (const auto& m : point_masses_) {
            const std::size_t j = *mesh_.index_of(m.node_id);
            out.template segment<dim>(node_dofs * j) += m.mass * v.template segment<dim>(node_dofs * j);
        }
    }
    /// Q_g: gravity on the elements and point masses (constant per topology).
    const vector& gravity_force() const { return gravity_force_; }

    /// Q = load_factor (Q_g + point forces + distributed loads) + elastic + Kelvin-Voigt forces at (t, q, q_dot).
    /// With damping_power, also the Kelvin-Voigt power -q_dot^T Q_d of the same evaluation (as
    /// damping_power(q, q_dot)) [W].
    void forces(scalar t, const vector& q, const vector& q_dot, vector& Q, scalar* damping_power = nullptr) const;

    /// Q as in forces(), and A = c_M M + c_D D + c_K K with D = -dQ/dq_dot, K = -dQ/dq (follower loads' load
    /// stiffness included), refilled in place in a matrix that has iteration_matrix_pattern(). With `symmetric`
    /// the element tangents are replaced by their symmetric parts (for Cholesky solvers; the non-symmetric
    /// part is the small Kelvin-Voigt term EA C deps (d2eps e_dot)^T, so Newton stays fast), and so is the
    /// load stiffness of follower forces (which then costs Newton its quadratic convergence).
    /// A may have the whole pattern or its upper triangle (iteration_matrix_pattern(true)), which is filled
    /// with the symmetric part whatever `symmetric` says.
    void forces_and_iteration_matrix(scalar t, const vector& q, const vector& q_dot, scalar c_M, scalar c_D, scalar c_K,
                                     bool symmetric, vector& Q, sparse_matrix& A, scalar* damping_power = nullptr) const;

    /// Phi(q, t) and Phi_q (refilled in a matrix with constraint_jacobian_pattern()).
    void constraints(scalar t, const vector& q, vector& phi, sparse_matrix& jacobian) const {
        check_size(q, "q");
        phi.resize(constraint_rows_);
        if (jacobian.nonZeros() != constraint_pattern_.nonZeros() || jacobian.cols() != dofs())
            throw std::invalid_argument("cable_problem: constraint Jacobian does not have the current pattern");
        scalar* values = jacobian.valuePtr();
        for (std::size_t c = 0; c < constraints_.size(); ++c) {
            const auto& block = constraint_blocks_[c];
            gather(block.node_indices, q, local_x_);
            constraints_[c].evaluate(t, local_x_, local_phi_, local_jacobian_);
            check_constraint_shape(constraints_[c], local_phi_, &local_jacobian_, "evaluate");
            phi.segment(block.row, constraints_[c].rows) = local_phi_;
            const Eigen::Index local_cols = local_jacobian_.cols();
            for (Eigen::Index lc = 0; lc < local_cols; ++lc)
                for (int lr = 0; lr < constraints_[c].rows; ++lr)
                    values[block.slots[lc * constraints_[c].rows + lr]] = local_jacobian_(lr, lc);
        }
    }

    /// gamma with Phi_q q_dd = gamma: -(Phi_q q_dot)_q q_dot - 2 Phi_qt q_dot - Phi_tt.
    void constraint_acceleration_rhs(scalar t, const vector& q, const vector& q_dot, vector& gamma) const {
        check_size(q, "q");
        check_size(q_dot, "q_dot");
        gamma.resize(constraint_rows_);
        for (std::size_t c = 0; c < constraints_.size(); ++c) {
            const auto& block = constraint_blocks_[c];
            gather(block.node_indices, q, local_x_);
            gather(block.node_indices, q_dot, local_x_dot_);
            constraints_[c].acceleration_rhs(t, local_x_, local_x_dot_, local_phi_);
            check_constraint_shape(constraints_[c], local_phi_, nullptr, "acceleration_rhs");
            gamma.segment(block.row, constraints_[c].rows) = local_phi_;
        }
    }

    // --- model validation (issue 11) -----------------------------------------------------------------
    /// Checks the model before a run at (t, q) and throws std::invalid_argument saying what is wrong:
    ///  - q of the wrong size or not finite;
    ///  - a constraint whose phi, Jacobian or gamma has the wrong shape (named);
    ///  - dependent constraint rows (rank of Phi_q, rows scaled to unit length, below options.rank_tolerance):
    ///    the constraints involved are named with their nodes, and called contradictory when they cannot
    ///    hold together at q (a least-squares residual above constraint_tolerance), redundant otherwise;
    ///  - a constraint that q violates by more than options.constraint_tolerance (named, with |Phi|);
    ///  - for model_purpose::static_equilibrium, a pure cable (EI = 0) with an element not in tension at one
    ///    of its axial Gauss points: its stiffness matrix is singular there (transverse motions cost no energy),
    ///    so Newton has no direction; start from a stretched configuration, or give EI > 0.
    void check_model(scalar t, const vector& q, model_purpose purpose = model_purpose::dynamic,
                     const model_check_options& options = {}) const;

    // --- energies (THEORY.md section 2) ----------------------------------------------------------
    scalar kinetic_energy(const vector& q_dot) const {
        vector momentum;
        mass_times(q_dot, momentum);
        return q_dot.dot(momentum) / 2;
    }
    scalar strain_energy(const vector& q) const;
    /// V = -Q_g^T q: zero at y = 0 for gravity along -y (zero without gravity; at load factor 1, as dynamics runs).
    scalar gravity_potential(const vector& q) const { return -gravity_force_.dot(q); }
    /// -q_dot^T Q_d >= 0, the power the Kelvin-Voigt damping dissipates [W].
    scalar damping_power(const vector& q, const vector& q_dot) const;
    /// Linear momentum Int rho A r_dot ds plus the point masses' [kg m/s] (exact for the cubic: the weights of
    /// gravity_force per unit g).
    space_vector linear_momentum(const vector& q_dot) const {
        check_size(q_dot, "q_dot");
        space_vector p = space_vector::Zero();
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            const scalar L = mesh_.element_length(i), m = properties_.mass_per_length() * L;
            const scalar weights[4] = {scalar(0.5), L / 12, scalar(0.5), -L / 12};
            for (int k = 0; k < 4; ++k) p += m * weights[k] * q_dot.template segment<dim>(node_dofs * i + dim * k);
        }
        for (const auto& mass : point_masses_)
            p += mass.mass * q_dot.template segment<dim>(node_dofs * *mesh_.index_of(mass.node_id));
        return p;
    }
    /// Angular momentum about `origin`, Int rho A (r - origin) x r_dot ds plus the point masses' [kg m^2/s]: with
    /// the consistent mass m_kl (M_e = m (x) I), sum_kl m_kl e_k x e_dot_l - origin x p, exact for the cubic. A
    /// 3-vector in space, the scalar (z) component in the plane.
    auto angular_momentum(const vector& q, const vector& q_dot, const space_vector& origin) const {
        check_size(q, "q");
        check_size(q_dot, "q_dot");
        const auto cross = [](const space_vector& a, const space_vector& b) {
            if constexpr (dim == 2)
                return cross2(a, b);
            else
                return space_vector(a.cross(b));
        };
        using value = decltype(cross(origin, origin));
        value h = cross(origin, origin);  // zero of the right type
        for (std::size_t i = 0; i < elements_.size(); ++i)
            for (int k = 0; k < 4; ++k)
                for (int l = 0; l < 4; ++l)
                    h += element_mass_block(i)(k, l) * cross(q.template segment<dim>(node_dofs * i + dim * k),
                                                               q_dot.template segment<dim>(node_dofs * i + dim * l));
        for (const auto& mass : point_masses_) {
            const Eigen::Index j = static_cast<Eigen::Index>(node_dofs * *mesh_.index_of(mass.node_id));
            h += mass.mass * cross(q.template segment<dim>(j), q_dot.template segment<dim>(j));
        }
        return value(h - cross(origin, linear_momentum(q_dot)));
    }

    /// Total mass of cable and point masses [kg].
    scalar total_mass() const {
        scalar mass = properties_.mass_per_length() * mesh_.length();
        for (const auto& m : point_masses_) mass += m.mass;
        return mass;
    }

private:
    struct constraint_block {
        Eigen::Index row;
        std::vector<std::size_t> node_indices;
        std::vector<Eigen::Index> slots;  ///< local (row, col) column-major -> Jacobian value index
    };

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

    void check_constraint_shape(const node_constraint<scalar>& c, const vector& values,
                                const typename node_constraint<scalar>::matrix* jacobian, const char* what) const {
        const Eigen::Index columns = static_cast<Eigen::Index>(node_dofs * c.node_ids.size());
        if (values.size() != c.rows || (jacobian && (jacobian->rows() != c.rows || jacobian->cols() != columns))) {
            std::ostringstream message;
            message << "cable_problem: constraint '" << c.name << "' (" << c.rows << " rows on " << c.node_ids.size()
                    << " nodes) returned from " << what << " " << (jacobian ? "phi" : "gamma") << " of length "
                    << values.size();
            if (jacobian) message << " and a " << jacobian->rows() << " x " << jacobian->cols() << " Jacobian";
            message << "; expected length " << c.rows;
            if (jacobian) message << " and " << c.rows << " x " << columns;
            throw std::invalid_argument(message.str());
        }
        if (!values.allFinite() || (jacobian && !jacobian->allFinite()))
            throw std::invalid_argument("cable_problem: constraint '" + c.name + "' returned NaN or infinity from " +
                                        what);
    }

    /// See check_model(): the rank of Phi_q built constraint by constraint, naming the first dependent set.
    void check_constraint_rank(const vector& phi, const sparse_matrix& jacobian, const model_check_options& options) const {
        using dense = Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic>;
        const dense full = dense(jacobian);
        dense accepted(0, dofs());
        for (std::size_t c = 0; c < constraints_.size(); ++c) {
            const auto& block = constraint_blocks_[c];
            dense rows = full.middleRows(block.row, constraints_[c].rows);
            for (Eigen::Index r = 0; r < rows.rows(); ++r) {
                const scalar norm = rows.row(r).norm();
                if (!(norm > 0))
                    throw std::invalid_argument("cable_problem::check_model: row " + std::to_string(r) + " of '" +
                                                constraints_[c].name + "' has a zero Jacobian (it constrains nothing)");
                rows.row(r) /= norm;
            }
            dense stacked(accepted.rows() + rows.rows(), dofs());
            stacked << accepted, rows;
            Eigen::ColPivHouseholderQR<dense> qr(stacked.transpose());
            qr.setThreshold(options.rank_tolerance);
            if (qr.rank() == stacked.rows()) {
                accepted = stacked;
                continue;
            }
            // the constraints before c that share a node with it, and whether they can hold together
            std::vector<std::size_t> involved;
            for (std::size_t other = 0; other < c; ++other)
                for (std::size_t id : constraints_[other].node_ids)
                    if (std::find(constraints_[c].node_ids.begin(), constraints_[c].node_ids.end(), id) !=
                        constraints_[c].node_ids.end()) {
                        involved.push_back(other);
                        break;
                    }
            involved.push_back(c);
            Eigen::Index group_rows = 0;
            for (std::size_t k : involved) group_rows += constraints_[k].rows;
            dense group(group_rows, dofs());
            vector group_phi(group_rows);
            Eigen::Index row = 0;
            for (std::size_t k : involved) {
                group.middleRows(row, constraints_[k].rows) = full.middleRows(constraint_blocks_[k].row, constraints_[k].rows);
                group_phi.segment(row, constraints_[k].rows) = phi.segment(constraint_blocks_[k].row, constraints_[k].rows);
                row += constraints_[k].rows;
            }
            // the smallest change dq with group dq = -phi; a residual left means no dq satisfies all of them
            const vector step = group.completeOrthogonalDecomposition().solve(-group_phi);
            const scalar residual = (group * step + group_phi).template lpNorm<Eigen::Infinity>();
            std::ostringstream message;
            message.precision(6);
            message << "cable_problem::check_model: ";
            if (involved.size() == 1) {
                message << "the rows of '" << constraints_[c].name << "' are linearly dependent";
            } else {
                message << "'" << constraints_[c].name << "' repeats conditions of ";
                for (std::size_t k = 0; k + 1 < involved.size(); ++k)
                    message << (k ? ", " : "") << "'" << constraints_[involved[k]].name << "'";
            }
            message << " on node";
            if (constraints_[c].node_ids.size() > 1) message << "s";
            for (std::size_t id : constraints_[c].node_ids) message << " " << id;
            if (residual > options.constraint_tolerance)
                message << ": they are contradictory (no configuration satisfies them all; they disagree by "
                        << residual << ")";
            else
                message << ": they are redundant (the same condition twice makes Phi_q rank-deficient); remove one";
            if (involved.size() == 1 && constraints_.size() > 1 && accepted.rows() > 0)
                message << " (or depend on the constraints added before it)";
            throw std::invalid_argument(message.str());
        }
    }

    static void check_gravity(const vector2& g) {
        require_parameter(is_finite(g(0)), "cable_problem", "gravity x", "finite", g(0), "m/s^2");
        require_parameter(is_finite(g(1)), "cable_problem", "gravity y", "finite", g(1), "m/s^2");
        if constexpr (dim == 3) require_parameter(is_finite(g(2)), "cable_problem", "gravity z", "finite", g(2), "m/s^2");
    }

    void check_size(const vector& v, const char* name) const {
        if (v.size() != dofs())
            throw std::invalid_argument(std::string("cable_problem: ") + name + " has size " + std::to_string(v.size()) +
                                        ", expected " + std::to_string(dofs()));
    }

    void gather(const std::vector<std::size_t>& nodes, const vector& q, vector& x) const {
        x.resize(static_cast<Eigen::Index>(node_dofs * nodes.size()));
        for (std::size_t k = 0; k < nodes.size(); ++k)
            x.template segment<node_dofs>(node_dofs * k) = q.template segment<node_dofs>(node_dofs * nodes[k]);
    }

    /// Q = load_factor (Q_g + point forces + distributed loads) at (t, q).
    void external_forces(scalar t, const vector& q, vector& Q) const {
        Q = gravity_force_;
        for (std::size_t k = 0; k < distributed_loads_.size(); ++k)
            Q += distributed_loads_[k].time(t).value * distributed_unit_forces_[k];
        for (const auto& f : point_forces_) {
            const std::size_t j = *mesh_.index_of(f.node_id);
            const vector2 F = f.force(t);
            if (f.frame == force_frame::global) {
                Q.template segment<dim>(node_dofs * j) += F;
            } else if constexpr (dim == 2) {  // add_point_force refuses followers in space
                const vector2 a = q.template segment<2>(4 * j + 2);
                const vector2 tangent = a / a.norm(), normal(-tangent(1), tangent(0));
                Q.template segment<2>(4 * j) += F(0) * tangent + F(1) * normal;
            }
        }
        if (load_factor_ != scalar(1)) Q *= load_factor_;
    }

    /// A += c_K K_load, K_load = -dQ_follower/dq on each follower force's (position, slope) block of its node
    /// (see loads.hpp); its symmetric part when `symmetric` (only the upper half of it when A is `upper`).
    void add_load_stiffness(scalar t, const vector& q, scalar c_K, bool symmetric, bool upper, sparse_matrix& A) const {
        if constexpr (dim == 2) {  // no follower forces in space
            if (c_K == scalar(0)) return;
            for (const auto& f : point_forces_) {
                if (f.frame != force_frame::tangent) continue;
                const std::size_t j = *mesh_.index_of(f.node_id);
                const vector2 F = f.force(t);
                const vector2 a = q.template segment<2>(4 * j + 2);
                const scalar length = a.norm();
                const vector2 tangent = a / length;
                Eigen::Matrix<scalar, 2, 2> rotation_sum;  // f_t I + f_n J
                rotation_sum << F(0), -F(1), F(1), F(0);
                const Eigen::Matrix<scalar, 2, 2> projector =
                    Eigen::Matrix<scalar, 2, 2>::Identity() - tangent * tangent.transpose();
                const Eigen::Matrix<scalar, 2, 2> block = -(c_K * load_factor_ / length) * rotation_sum * projector;
                for (int r = 0; r < 2; ++r)
                    for (int c = 0; c < 2; ++c) {
                        if (symmetric) {  // the block sits above the diagonal (position rows, slope columns)
                            A.valuePtr()[slot_of(A, 4 * j + r, 4 * j + 2 + c)] += block(r, c) / 2;
                            if (!upper) A.valuePtr()[slot_of(A, 4 * j + 2 + c, 4 * j + r)] += block(r, c) / 2;
                        } else {
                            A.valuePtr()[slot_of(A, 4 * j + r, 4 * j + 2 + c)] += block(r, c);
                        }
                    }
            }
        } else {
            (void)t, (void)q, (void)c_K, (void)symmetric, (void)upper, (void)A;
        }
    }

    // --- the chain pattern: column col (of node J = col / n, n = node_dofs) holds the rows of nodes J - 1, J
    // (and J + 1 in the whole pattern), ascending; in the upper triangle only those up to col ---
    static Eigen::Index column_first_row(Eigen::Index col) {
        return node_dofs * std::max<Eigen::Index>(col / node_dofs - 1, 0);
    }
    Eigen::Index full_nonzeros() const {
        const Eigen::Index nodes = dofs() / node_dofs;
        return node_dofs * node_dofs * (3 * nodes - 2);
    }
    Eigen::Index upper_nonzeros() const {
        const Eigen::Index nodes = dofs() / node_dofs;
        return node_dofs * node_dofs * (nodes - 1) + node_dofs * (node_dofs + 1) / 2 * nodes;
    }
    /// The value index of (row, col) in a chain pattern with the column starts `outer`.
    static Eigen::Index chain_slot(const typename sparse_matrix::StorageIndex* outer, Eigen::Index row, Eigen::Index col) {
        return outer[col] + (row - column_first_row(col));
    }

    /// Ae += c_M M_e (M_e = m_e (x) I_dim, THEORY.md section 1).
    void add_element_mass(std::size_t i, scalar c_M, typename Element::matrix8& Ae) const {
        const auto& m = element_mass_block(i);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                const scalar v = c_M * m(r, c);
                for (int d = 0; d < dim; ++d) Ae(dim * r + d, dim * c + d) += v;
            }
    }
    /// The symmetric part of element i's block into A (its upper triangle only if `upper`, else whole).
    void scatter_symmetric(std::size_t i, const typename Element::matrix8& Ae, bool upper, sparse_matrix& A) const {
        const auto* outer = A.outerIndexPtr();
        scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
        for (int c = 0; c < element_dofs; ++c) {
            scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r <= c; ++r) column[r] += (Ae(r, c) + Ae(c, r)) / 2;
            if (!upper)
                for (int r = c + 1; r < element_dofs; ++r) column[r] += (Ae(r, c) + Ae(c, r)) / 2;
        }
    }
    /// Element i's block into A: its upper triangle (as the element's symmetric kernel fills it) into the
    /// upper pattern, or the whole block into the whole pattern.
    void scatter(std::size_t i, const typename Element::matrix8& Ae, sparse_matrix& A, bool upper = false) const {
        const auto* outer = A.outerIndexPtr();
        scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
        for (int c = 0; c < element_dofs; ++c) {
            scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r < (upper ? c + 1 : element_dofs); ++r) column[r] += Ae(r, c);
        }
    }
    void add_point_masses(scalar c_M, sparse_matrix& A) const {
        for (const auto& m : point_masses_) {
            const Eigen::Index j = static_cast<Eigen::Index>(*mesh_.index_of(m.node_id));
            for (Eigen::Index d = 0; d < dim; ++d)
                A.valuePtr()[chain_slot(A.outerIndexPtr(), node_dofs * j + d, node_dofs * j + d)] += c_M * m.mass;
        }
    }
    /// A += c_M M in a chain pattern (whole or upper).
    void add_mass(scalar c_M, sparse_matrix& A) const {
        const bool upper = A.nonZeros() == upper_nonzeros();
        typename Element::matrix8 Me;
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            Me.setZero();
            add_element_mass(i, c_M, Me);
            scatter_symmetric(i, Me, upper, A);
        }
        add_point_masses(c_M, A);
    }

    static Eigen::Index slot_of(const sparse_matrix& m, Eigen::Index row, Eigen::Index col) {
        const auto* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
        const auto* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
        const auto* found = std::lower_bound(begin, end, static_cast<typename sparse_matrix::StorageIndex>(row));
        if (found == end || *found != row) throw std::logic_error("cable_problem: entry outside the pattern");
        return static_cast<Eigen::Index>(found - m.innerIndexPtr());
    }

    /// Rebuilds elements, pattern, scatter maps, mass matrix, gravity and constraint rows for the current mesh.
    void rebuild() {
        const Eigen::Index n = dofs();
        elements_.clear();
        for (std::size_t i = 0; i < mesh_.element_count(); ++i)
            elements_.emplace_back(mesh_.element_length(i), properties_, orders_);

        // mass blocks and gravity (the iteration matrix's chain pattern is built on demand)
        gravity_force_.setZero(n);
        mass_blocks_.clear();
        element_mass_block_index_.clear();
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            const auto Me = elements_[i].mass_matrix();
            Eigen::Matrix<scalar, 4, 4> block;
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) block(r, c) = Me(dim * r, dim * c);
            element_mass_block_index_.push_back(mass_block_index(block));
            gravity_force_.template segment<element_dofs>(node_dofs * i) += elements_[i].gravity_force(gravity_);
        }
        for (const auto& m : point_masses_) {
            const std::size_t j = *mesh_.index_of(m.node_id);
            gravity_force_.template segment<dim>(node_dofs * j) += m.mass * gravity_;
        }

        // distributed loads: Int S^T w ds over each element's overlap with [start, end] (3 Gauss points: exact
        // for the cubic S times a constant w)
        distributed_unit_forces_.clear();
        const auto rule = gauss_legendre_unit<scalar>(3);
        for (const auto& load : distributed_loads_) {
            vector unit = vector::Zero(n);
            for (std::size_t i = 0; i < elements_.size(); ++i) {
                const scalar a = std::max(load.start, mesh_.element_start(i)) - mesh_.element_start(i);
                const scalar b = std::min(load.end, mesh_.element_start(i) + mesh_.element_length(i)) -
                                 mesh_.element_start(i);
                if (!(b > a)) continue;
                for (std::size_t k = 0; k < rule.size(); ++k) {
                    const scalar x = a + rule.points[k] * (b - a);
                    const auto shape = hermite_shape<scalar>(x, mesh_.element_length(i));
                    for (int node_vector = 0; node_vector < 4; ++node_vector)
                        unit.template segment<dim>(node_dofs * i + dim * node_vector) +=
                            rule.weights[k] * (b - a) * shape.value(node_vector) * load.intensity;
                }
            }
            distributed_unit_forces_.push_back(std::move(unit));
        }

        // constraint rows
        constraint_blocks_.clear();
        std::vector<Eigen::Triplet<scalar>> jacobian_entries;
        Eigen::Index row = 0;
        for (const auto& c : constraints_) {
            constraint_block block{row, {}, {}};
            for (std::size_t id : c.node_ids) block.node_indices.push_back(node_index_or_throw(id, c.name.c_str()));
            for (std::size_t k = 0; k < block.node_indices.size(); ++k)
                for (int d = 0; d < node_dofs; ++d)
                    for (int r = 0; r < c.rows; ++r)
                        jacobian_entries.emplace_back(row + r, node_dofs * block.node_indices[k] + d, scalar(0));
            constraint_blocks_.push_back(std::move(block));
            row += c.rows;
        }
        constraint_rows_ = row;
        constraint_pattern_.resize(constraint_rows_, n);
        constraint_pattern_.setFromTriplets(jacobian_entries.begin(), jacobian_entries.end());
        constraint_pattern_.makeCompressed();
        for (std::size_t ci = 0; ci < constraints_.size(); ++ci) {
            auto& block = constraint_blocks_[ci];
            for (std::size_t k = 0; k < block.node_indices.size(); ++k)
                for (int d = 0; d < node_dofs; ++d)
                    for (int r = 0; r < constraints_[ci].rows; ++r)
                        block.slots.push_back(
                            slot_of(constraint_pattern_, block.row + r, node_dofs * block.node_indices[k] + d));
        }
    }

    line_mesh<scalar> mesh_;
    cable_properties<scalar> properties_;
    quadrature_orders orders_;
    vector2 gravity_;
    std::vector<node_constraint<scalar>> constraints_;
    std::vector<point_mass<scalar>> point_masses_;
    std::vector<point_force_type> point_forces_;
    std::vector<distributed_load_type> distributed_loads_;
    scalar load_factor_ = 1;

    // caches of the current topology (rebuild())
    std::vector<Element> elements_;
    sparse_matrix constraint_pattern_;
    /// The distinct scalar 4 x 4 factors of the elements' M_e, and which is each element's: elements of equal
    /// length and section share one (a uniform mesh has one, a mesh made by division a few), so that
    /// mass_times(), which runs in every Newton iteration, reads 4 B per element where a block per element
    /// took 128.
    std::vector<Eigen::Matrix<scalar, 4, 4>> mass_blocks_;
    std::vector<std::uint32_t> element_mass_block_index_;
    const Eigen::Matrix<scalar, 4, 4>& element_mass_block(std::size_t i) const {
        return mass_blocks_[element_mass_block_index_[i]];
    }
    /// The index of `block` in mass_blocks_, which it joins if it is not there: looked for among the first
    /// 64 distinct blocks and the last one (a mesh with more distinct lengths, a graded one, shares less).
    std::uint32_t mass_block_index(const Eigen::Matrix<scalar, 4, 4>& block) {
        const std::size_t searched = std::min<std::size_t>(mass_blocks_.size(), 64);
        for (std::size_t k = 0; k < searched; ++k)
            if (mass_blocks_[k] == block) return static_cast<std::uint32_t>(k);
        if (mass_blocks_.size() > searched && mass_blocks_.back() == block)
            return static_cast<std::uint32_t>(mass_blocks_.size() - 1);
        mass_blocks_.push_back(block);
        return static_cast<std::uint32_t>(mass_blocks_.size() - 1);
    }
    std::vector<constraint_block> constraint_blocks_;
    Eigen::Index constraint_rows_ = 0;
    vector gravity_force_;
    std::vector<vector> distributed_unit_forces_;  ///< Int S^T w ds of each distributed load (before f(t))
    mutable vector local_x_, local_x_dot_, local_phi_;
    mutable typename node_constraint<scalar>::matrix local_jacobian_;
};

// The members that run the element kernels over the cable, defined outside the class so that an explicit
// instantiation declaration (AANCF_COMPILED_INSTANCES, below) keeps them out of the files that use a
// compiled instance: they are most of cable_problem's compile time.
template <class Element>
void cable_problem<Element>::forces(scalar t, const vector& q, const vector& q_dot, vector& Q,
                                    scalar* damping_power) const {
    check_size(q, "q");
    check_size(q_dot, "q_dot");
    external_forces(t, q, Q);
    typename Element::vector8 Qe;
    scalar power = 0, element_power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) {
        elements_[i].internal_forces(q.template segment<element_dofs>(node_dofs * i), q_dot.template segment<element_dofs>(node_dofs * i), Qe,
                                     damping_power ? &element_power : nullptr);
        Q.template segment<element_dofs>(node_dofs * i) += Qe;
        power += element_power;
    }
    if (damping_power) *damping_power = power;
}

template <class Element>
void cable_problem<Element>::forces_and_iteration_matrix(scalar t, const vector& q, const vector& q_dot,
                                                         scalar c_M, scalar c_D, scalar c_K, bool symmetric, vector& Q,
                                                         sparse_matrix& A, scalar* damping_power) const {
    check_size(q, "q");
    check_size(q_dot, "q_dot");
    const bool upper = A.nonZeros() == upper_nonzeros();
    if (A.rows() != dofs() || A.cols() != dofs() || !A.isCompressed() ||
        (!upper && A.nonZeros() != full_nonzeros()))
        throw std::invalid_argument("cable_problem: iteration matrix does not have the current pattern");
    external_forces(t, q, Q);
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), scalar(0));
    typename Element::vector8 Qe;
    typename Element::matrix8 Ae;
    scalar power = 0, element_power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) {
        const auto e = q.template segment<element_dofs>(node_dofs * i);
        const auto e_dot = q_dot.template segment<element_dofs>(node_dofs * i);
        scalar* const power_out = damping_power ? &element_power : nullptr;
        if constexpr (detail::has_symmetric_tangent<Element>::value) {
            if (upper) {  // the element's symmetric kernel fills just the upper triangle
                elements_[i].internal_forces_and_symmetric_tangent(e, e_dot, c_D, c_K, Qe, Ae, power_out);
                add_element_mass(i, c_M, Ae);
                scatter(i, Ae, A, true);
                Q.template segment<element_dofs>(node_dofs * i) += Qe;
                power += element_power;
                continue;
            }
        }
        elements_[i].internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Qe, Ae, power_out);
        Q.template segment<element_dofs>(node_dofs * i) += Qe;
        power += element_power;
        add_element_mass(i, c_M, Ae);
        if (upper || symmetric)
            scatter_symmetric(i, Ae, upper, A);
        else
            scatter(i, Ae, A);
    }
    add_point_masses(c_M, A);
    add_load_stiffness(t, q, c_K, symmetric || upper, upper, A);
    if (damping_power) *damping_power = power;
}

template <class Element>
void cable_problem<Element>::check_model(scalar t, const vector& q, model_purpose purpose,
                                         const model_check_options& options) const {
    check_size(q, "q");
    if (!q.allFinite()) throw std::invalid_argument("cable_problem::check_model: q contains NaN or infinity");
    const vector q_dot = vector::Zero(dofs());
    vector gamma;
    constraint_acceleration_rhs(t, q, q_dot, gamma);  // shapes of gamma
    vector phi;
    sparse_matrix jacobian = constraint_pattern_;
    constraints(t, q, phi, jacobian);  // shapes of phi and the Jacobian
    check_constraint_rank(phi, jacobian, options);
    for (std::size_t c = 0; c < constraints_.size(); ++c) {
        const auto& block = constraint_blocks_[c];
        const scalar violation = phi.segment(block.row, constraints_[c].rows).template lpNorm<Eigen::Infinity>();
        if (!(violation <= options.constraint_tolerance)) {
            std::ostringstream message;
            message.precision(6);
            message << "cable_problem::check_model: the state at t = " << t << " s violates " << constraints_[c].name
                    << " by " << violation << " (max |Phi|, in its units: m for positions; tolerance "
                    << options.constraint_tolerance << "); phi = [" << phi.segment(block.row, constraints_[c].rows).transpose()
                    << "]";
            throw std::invalid_argument(message.str());
        }
    }
    if (purpose == model_purpose::static_equilibrium && properties_.pure_cable()) {
        const auto rule = gauss_legendre_unit<scalar>(orders_.axial);
        for (std::size_t i = 0; i < elements_.size(); ++i)
            for (scalar point : rule.points) {
                const scalar x = point * mesh_.element_length(i);
                const scalar strain = elements_[i].axial_strain_at(q.template segment<element_dofs>(node_dofs * i), x);
                if (!(strain > 0)) {
                    std::ostringstream message;
                    message.precision(6);
                    message << "cable_problem::check_model: a pure cable (EI = 0) has no stiffness across a slack "
                               "element, so its static problem is singular there: element "
                            << i << " (s = " << mesh_.element_start(i) + x << " m) has axial strain " << strain
                            << " <= 0 in the starting configuration; start from a stretched one (a pre-stretch, "
                               "or supports farther apart than its length) or give EI > 0";
                    throw std::invalid_argument(message.str());
                }
            }
    }
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::strain_energy(const vector& q) const {
    scalar energy = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) energy += elements_[i].strain_energy(q.template segment<element_dofs>(node_dofs * i));
    return energy;
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::damping_power(const vector& q, const vector& q_dot) const {
    scalar power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i)
        power += elements_[i].damping_power(q.template segment<element_dofs>(node_dofs * i), q_dot.template segment<element_dofs>(node_dofs * i));
    return power;
}

/// The element types of cable_problem's compiled instances (the library aancf_instances, instances/), as
/// X(axial strain, curvature), each in 2D and 3D: the default element, and the programs' other three pairs of
/// strain measures (examples/common/run_loop.hpp).
#define AANCF_DEFAULT_CABLE_MEASURES(X) X(green_lagrange_strain, geometric_curvature)
#define AANCF_OTHER_CABLE_MEASURES(X)              \
    X(green_lagrange_strain, material_curvature)   \
    X(engineering_strain, geometric_curvature)     \
    X(engineering_strain, material_curvature)

// Code linked to aancf_instances (the tests and programs of this project) uses its compiled members instead
// of instantiating them in every file: AANCF_COMPILED_INSTANCES = 1 for the default element's, 2 for all
// eight. A header-only user defines nothing and instantiates what it uses, as before.
#ifdef AANCF_COMPILED_INSTANCES
#define AANCF_EXTERN_CABLE_PROBLEM(Axial, Curvature)                                \
    extern template class cable_problem<ancf_cable_element<double, Axial, Curvature, 2>>; \
    extern template class cable_problem<ancf_cable_element<double, Axial, Curvature, 3>>;
AANCF_DEFAULT_CABLE_MEASURES(AANCF_EXTERN_CABLE_PROBLEM)
#if AANCF_COMPILED_INSTANCES >= 2
AANCF_OTHER_CABLE_MEASURES(AANCF_EXTERN_CABLE_PROBLEM)
#endif
#undef AANCF_EXTERN_CABLE_PROBLEM
#endif

}  // namespace aancf

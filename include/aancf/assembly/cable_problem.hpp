#pragma once
/// @file cable_problem.hpp
/// A chain of ANCF cable elements with supports and loads, assembled as the constrained dynamic
/// problem M q_dd + Phi_q^T lambda = Q(q, q_dot, t), Phi(q, t) = 0 (THEORY.md section 2).
///
/// This is the interface an integrator sees (the HHT stepper knows nothing else):
///   dofs(), constraint_count(), topology_version()
///   iteration_matrix_pattern(upper_triangle_only), constraint_jacobian_pattern()  -- sparsity, fixed per topology
///   forces(t, q, q_dot, Q), mass_times(v, out)
///   forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, symmetric, Q, A)   -- A = c_M M + c_D D + c_K K
///   constraints(t, q, Phi, Phi_q), constraint_acceleration_rhs(t, q, q_dot, gamma)
///
/// Node j's coordinates [r_j; r_x,j] are q(4j .. 4j+3), nodes ordered along the cable, so element i
/// reads the contiguous q(4i .. 4i+7) and the iteration matrix is block tridiagonal in 4 x 4 node blocks.
/// Its pattern is that chain (all of it, or its upper triangle for symmetric solvers), so the scatter of
/// an element's 8 x 8 block is computed from the column starts (no map is stored); each Newton iteration
/// refills values in place.
///
///     aancf::cable_problem<> cable(aancf::line_mesh<double>(3.0, 36), props);
///     cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
///     Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0});
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/element/ancf_cable.hpp"
#include "aancf/mesh/line_mesh.hpp"
#include "aancf/model/cable_properties.hpp"
#include "aancf/model/constraints.hpp"
#include "aancf/model/loads.hpp"

namespace aancf {

namespace detail {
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
}  // namespace detail

template <class Element = ancf_cable_element<double>>
class cable_problem {
public:
    using element_type = Element;
    using scalar = typename Element::scalar_type;
    using vector = Eigen::Matrix<scalar, Eigen::Dynamic, 1>;
    using vector2 = Eigen::Matrix<scalar, 2, 1>;
    using sparse_matrix = Eigen::SparseMatrix<scalar>;
    static constexpr int node_dofs = 4;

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
    void add_point_force(point_force<scalar> force) {
        node_index_or_throw(force.node_id, "point_force");
        point_forces_.push_back(std::move(force));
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
            q.template segment<2>(4 * j) = origin + mesh_.node_at(j).s * d;
            q.template segment<2>(4 * j + 2) = d;
        }
        return q;
    }

    // --- the problem interface -------------------------------------------------------------------
    Eigen::Index dofs() const { return static_cast<Eigen::Index>(node_dofs * mesh_.node_count()); }
    Eigen::Index constraint_count() const { return constraint_rows_; }
    std::size_t topology_version() const { return mesh_.topology_version(); }
    /// The pattern of the iteration matrix: the chain of 4 x 4 node blocks, whole or (upper_triangle_only,
    /// for solvers that read only that) its upper triangle. Built on demand (the caller keeps it).
    sparse_matrix iteration_matrix_pattern(bool upper_triangle_only = false) const {
        const Eigen::Index n = dofs();
        sparse_matrix pattern(n, n);
        pattern.reserve(upper_triangle_only ? upper_nonzeros() : full_nonzeros());
        // column by column: the rows of the previous, own and (full only) next node, ascending
        std::vector<typename sparse_matrix::StorageIndex> outer(static_cast<std::size_t>(n + 1), 0);
        for (Eigen::Index col = 0; col < n; ++col) {
            const Eigen::Index first = column_first_row(col);
            const Eigen::Index last = upper_triangle_only ? col : std::min(n - 1, 4 * (col / 4) + 7);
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
    /// out = M v, element by element (M_e is rho A L/420 [...] (x) I2: a 4 x 4 block per direction), which
    /// is several times cheaper than a general sparse product.
    void mass_times(const vector& v, vector& out) const {
        check_size(v, "v");
        out.setZero(dofs());
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            const Eigen::Map<const Eigen::Matrix<scalar, 2, 4>> nodal(v.data() + 4 * i);
            Eigen::Map<Eigen::Matrix<scalar, 2, 4>> result(out.data() + 4 * i);
            result.noalias() += nodal * element_mass_blocks_[i];  // (M_e (x) I2) e = E m_e (m_e symmetric)
        }
        for (const auto& m : point_masses_) {
            const std::size_t j = *mesh_.index_of(m.node_id);
            out.template segment<2>(4 * j) += m.mass * v.template segment<2>(4 * j);
        }
    }
    /// Q_g: gravity on the elements and point masses (constant per topology).
    const vector& gravity_force() const { return gravity_force_; }

    /// Q = Q_g + point forces + elastic + Kelvin-Voigt forces at (t, q, q_dot). With damping_power, also
    /// the Kelvin-Voigt power -q_dot^T Q_d of the same evaluation (as damping_power(q, q_dot)) [W].
    void forces(scalar t, const vector& q, const vector& q_dot, vector& Q, scalar* damping_power = nullptr) const {
        check_size(q, "q");
        check_size(q_dot, "q_dot");
        external_forces(t, Q);
        typename Element::vector8 Qe;
        scalar power = 0, element_power = 0;
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            elements_[i].internal_forces(q.template segment<8>(4 * i), q_dot.template segment<8>(4 * i), Qe,
                                         damping_power ? &element_power : nullptr);
            Q.template segment<8>(4 * i) += Qe;
            power += element_power;
        }
        if (damping_power) *damping_power = power;
    }

    /// Q as in forces(), and A = c_M M + c_D D + c_K K with D = -dQ/dq_dot, K = -dQ/dq, refilled in place in
    /// a matrix that has iteration_matrix_pattern(). With `symmetric` the element tangents are replaced by
    /// their symmetric parts (for Cholesky solvers; the non-symmetric part is the small Kelvin-Voigt term
    /// EA C deps (d2eps e_dot)^T, so Newton stays fast).
    /// A may have the whole pattern or its upper triangle (iteration_matrix_pattern(true)), which is filled
    /// with the symmetric part whatever `symmetric` says.
    void forces_and_iteration_matrix(scalar t, const vector& q, const vector& q_dot, scalar c_M, scalar c_D, scalar c_K,
                                     bool symmetric, vector& Q, sparse_matrix& A, scalar* damping_power = nullptr) const {
        check_size(q, "q");
        check_size(q_dot, "q_dot");
        const bool upper = A.nonZeros() == upper_nonzeros();
        if (A.rows() != dofs() || A.cols() != dofs() || !A.isCompressed() ||
            (!upper && A.nonZeros() != full_nonzeros()))
            throw std::invalid_argument("cable_problem: iteration matrix does not have the current pattern");
        external_forces(t, Q);
        std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), scalar(0));
        typename Element::vector8 Qe;
        typename Element::matrix8 Ae;
        scalar power = 0, element_power = 0;
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            const auto e = q.template segment<8>(4 * i);
            const auto e_dot = q_dot.template segment<8>(4 * i);
            scalar* const power_out = damping_power ? &element_power : nullptr;
            if constexpr (detail::has_symmetric_tangent<Element>::value) {
                if (upper) {  // the element's symmetric kernel fills just the upper triangle
                    elements_[i].internal_forces_and_symmetric_tangent(e, e_dot, c_D, c_K, Qe, Ae, power_out);
                    add_element_mass(i, c_M, Ae);
                    scatter(i, Ae, A, true);
                    Q.template segment<8>(4 * i) += Qe;
                    power += element_power;
                    continue;
                }
            }
            elements_[i].internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Qe, Ae, power_out);
            Q.template segment<8>(4 * i) += Qe;
            power += element_power;
            add_element_mass(i, c_M, Ae);
            if (upper || symmetric)
                scatter_symmetric(i, Ae, upper, A);
            else
                scatter(i, Ae, A);
        }
        add_point_masses(c_M, A);
        if (damping_power) *damping_power = power;
    }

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
            phi.segment(block.row, constraints_[c].rows) = local_phi_;
            const Eigen::Index local_cols = local_jacobian_.cols();
            for (Eigen::Index lc = 0; lc < local_cols; ++lc)
                for (int lr = 0; lr < constraints_[c].rows; ++lr)
                    values[block.slots[lc * constraints_[c].rows + lr]] = local_jacobian_(lr, lc);
        }
    }

    /// gamma with Phi_q q_dd = gamma: -(Phi_q q_dot)_q q_dot - 2 Phi_qt q_dot - Phi_tt.
    void constraint_acceleration_rhs(scalar t, const vector& q, const vector& q_dot, vector& gamma) const {
        gamma.resize(constraint_rows_);
        for (std::size_t c = 0; c < constraints_.size(); ++c) {
            const auto& block = constraint_blocks_[c];
            gather(block.node_indices, q, local_x_);
            gather(block.node_indices, q_dot, local_x_dot_);
            constraints_[c].acceleration_rhs(t, local_x_, local_x_dot_, local_phi_);
            gamma.segment(block.row, constraints_[c].rows) = local_phi_;
        }
    }

    // --- energies (THEORY.md section 2) ----------------------------------------------------------
    scalar kinetic_energy(const vector& q_dot) const {
        vector momentum;
        mass_times(q_dot, momentum);
        return q_dot.dot(momentum) / 2;
    }
    scalar strain_energy(const vector& q) const {
        scalar energy = 0;
        for (std::size_t i = 0; i < elements_.size(); ++i) energy += elements_[i].strain_energy(q.template segment<8>(4 * i));
        return energy;
    }
    /// V = -Q_g^T q: zero at y = 0 for gravity along -y (zero without gravity).
    scalar gravity_potential(const vector& q) const { return -gravity_force_.dot(q); }
    /// -q_dot^T Q_d >= 0, the power the Kelvin-Voigt damping dissipates [W].
    scalar damping_power(const vector& q, const vector& q_dot) const {
        scalar power = 0;
        for (std::size_t i = 0; i < elements_.size(); ++i)
            power += elements_[i].damping_power(q.template segment<8>(4 * i), q_dot.template segment<8>(4 * i));
        return power;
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

    static void check_gravity(const vector2& g) {
        require_parameter(is_finite(g(0)), "cable_problem", "gravity x", "finite", g(0), "m/s^2");
        require_parameter(is_finite(g(1)), "cable_problem", "gravity y", "finite", g(1), "m/s^2");
    }

    void check_size(const vector& v, const char* name) const {
        if (v.size() != dofs())
            throw std::invalid_argument(std::string("cable_problem: ") + name + " has size " + std::to_string(v.size()) +
                                        ", expected " + std::to_string(dofs()));
    }

    void gather(const std::vector<std::size_t>& nodes, const vector& q, vector& x) const {
        x.resize(static_cast<Eigen::Index>(4 * nodes.size()));
        for (std::size_t k = 0; k < nodes.size(); ++k) x.template segment<4>(4 * k) = q.template segment<4>(4 * nodes[k]);
    }

    void external_forces(scalar t, vector& Q) const {
        Q = gravity_force_;
        for (const auto& f : point_forces_) Q.template segment<2>(4 * *mesh_.index_of(f.node_id)) += f.force(t);
    }

    // --- the chain pattern: column col (of node J = col / 4) holds the rows of nodes J - 1, J (and J + 1
    // in the whole pattern), ascending; in the upper triangle only those up to col ---
    static Eigen::Index column_first_row(Eigen::Index col) { return 4 * std::max<Eigen::Index>(col / 4 - 1, 0); }
    Eigen::Index full_nonzeros() const {
        const Eigen::Index nodes = dofs() / 4;
        return 16 * (3 * nodes - 2);
    }
    Eigen::Index upper_nonzeros() const {
        const Eigen::Index nodes = dofs() / 4;
        return 16 * (nodes - 1) + 10 * nodes;
    }
    /// The value index of (row, col) in a chain pattern with the column starts `outer`.
    static Eigen::Index chain_slot(const typename sparse_matrix::StorageIndex* outer, Eigen::Index row, Eigen::Index col) {
        return outer[col] + (row - column_first_row(col));
    }

    /// Ae += c_M M_e (M_e = m_e (x) I2, THEORY.md section 1).
    void add_element_mass(std::size_t i, scalar c_M, typename Element::matrix8& Ae) const {
        const auto& m = element_mass_blocks_[i];
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                const scalar v = c_M * m(r, c);
                Ae(2 * r, 2 * c) += v;
                Ae(2 * r + 1, 2 * c + 1) += v;
            }
    }
    /// The symmetric part of element i's block into A (its upper triangle only if `upper`, else whole).
    void scatter_symmetric(std::size_t i, const typename Element::matrix8& Ae, bool upper, sparse_matrix& A) const {
        const auto* outer = A.outerIndexPtr();
        scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(4 * i);
        for (int c = 0; c < 8; ++c) {
            scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r <= c; ++r) column[r] += (Ae(r, c) + Ae(c, r)) / 2;
            if (!upper)
                for (int r = c + 1; r < 8; ++r) column[r] += (Ae(r, c) + Ae(c, r)) / 2;
        }
    }
    /// Element i's block into A: its upper triangle (as the element's symmetric kernel fills it) into the
    /// upper pattern, or the whole block into the whole pattern.
    void scatter(std::size_t i, const typename Element::matrix8& Ae, sparse_matrix& A, bool upper = false) const {
        const auto* outer = A.outerIndexPtr();
        scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(4 * i);
        for (int c = 0; c < 8; ++c) {
            scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r < (upper ? c + 1 : 8); ++r) column[r] += Ae(r, c);
        }
    }
    void add_point_masses(scalar c_M, sparse_matrix& A) const {
        for (const auto& m : point_masses_) {
            const Eigen::Index j = static_cast<Eigen::Index>(*mesh_.index_of(m.node_id));
            for (Eigen::Index d = 0; d < 2; ++d)
                A.valuePtr()[chain_slot(A.outerIndexPtr(), 4 * j + d, 4 * j + d)] += c_M * m.mass;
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
        element_mass_blocks_.clear();
        for (std::size_t i = 0; i < elements_.size(); ++i) {
            const auto Me = elements_[i].mass_matrix();
            Eigen::Matrix<scalar, 4, 4> block;
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) block(r, c) = Me(2 * r, 2 * c);
            element_mass_blocks_.push_back(block);
            gravity_force_.template segment<8>(4 * i) += elements_[i].gravity_force(gravity_);
        }
        for (const auto& m : point_masses_) {
            const std::size_t j = *mesh_.index_of(m.node_id);
            gravity_force_.template segment<2>(4 * j) += m.mass * gravity_;
        }

        // constraint rows
        constraint_blocks_.clear();
        std::vector<Eigen::Triplet<scalar>> jacobian_entries;
        Eigen::Index row = 0;
        for (const auto& c : constraints_) {
            constraint_block block{row, {}, {}};
            for (std::size_t id : c.node_ids) block.node_indices.push_back(node_index_or_throw(id, c.name.c_str()));
            for (std::size_t k = 0; k < block.node_indices.size(); ++k)
                for (int d = 0; d < 4; ++d)
                    for (int r = 0; r < c.rows; ++r)
                        jacobian_entries.emplace_back(row + r, 4 * block.node_indices[k] + d, scalar(0));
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
                for (int d = 0; d < 4; ++d)
                    for (int r = 0; r < constraints_[ci].rows; ++r)
                        block.slots.push_back(slot_of(constraint_pattern_, block.row + r, 4 * block.node_indices[k] + d));
        }
    }

    line_mesh<scalar> mesh_;
    cable_properties<scalar> properties_;
    quadrature_orders orders_;
    vector2 gravity_;
    std::vector<node_constraint<scalar>> constraints_;
    std::vector<point_mass<scalar>> point_masses_;
    std::vector<point_force<scalar>> point_forces_;

    // caches of the current topology (rebuild())
    std::vector<Element> elements_;
    sparse_matrix constraint_pattern_;
    std::vector<Eigen::Matrix<scalar, 4, 4>> element_mass_blocks_;  ///< the scalar 4 x 4 factor of each M_e
    std::vector<constraint_block> constraint_blocks_;
    Eigen::Index constraint_rows_ = 0;
    vector gravity_force_;
    mutable vector local_x_, local_x_dot_, local_phi_;
    mutable typename node_constraint<scalar>::matrix local_jacobian_;
};

}  // namespace aancf

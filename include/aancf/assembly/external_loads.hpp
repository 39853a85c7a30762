#pragma once
/// @file external_loads.hpp
/// The external loads of a cable problem, their caches per mesh and their assembly: gravity on the elements
/// and the point masses (one consistent force per mesh), the distributed loads (Int S^T w ds per mesh, scaled
/// by f(t)), the point forces (dead or follower), the line loads added as types (any_line_load) and the point
/// loads added as types (any_point_load). The sum is taken in that order and multiplied by the load factor.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <vector>

#include "aancf/assembly/cable_element.hpp"
#include "aancf/assembly/chain_assembler.hpp"
#include "aancf/loads/any_line_load.hpp"
#include "aancf/loads/distributed_load.hpp"
#include "aancf/loads/gravity.hpp"
#include "aancf/loads/point_load.hpp"
#include "aancf/loads/point_loads.hpp"
#include "aancf/mesh/line_mesh.hpp"

namespace aancf {

template <class Element>
struct external_loads {
    using scalar = typename Element::scalar_type;
    static constexpr int dim = detail::element_dimension<Element>::value;
    static constexpr int node_dofs = 2 * dim;
    using vector = Eigen::Matrix<scalar, Eigen::Dynamic, 1>;
    using sparse_matrix = Eigen::SparseMatrix<scalar>;
    using assembler_type = chain_assembler<scalar, dim>;
    using line_load_type = any_line_load<Element>;

    std::vector<point_force<scalar, dim>> point_forces;
    std::vector<distributed_load<scalar, dim>> distributed_loads;
    std::vector<line_load_type> line_loads;
    std::vector<any_point_load<scalar, dim>> point_loads;

    // caches of the current mesh (rebuild())
    vector gravity_force;                         ///< Q_g of the elements and the point masses
    std::vector<vector> distributed_unit_forces;  ///< Int S^T w ds of each distributed load (before f(t))

    /// The dead loads' consistent forces for the mesh: gravity on the elements and the point masses, each
    /// distributed load's Int S^T w ds at f(t) = 1, and those of the line loads added as types.
    void rebuild(const line_mesh<scalar>& mesh, const std::vector<Element>& elements,
                 const gravity_load<scalar, dim>& gravity, const std::vector<point_mass<scalar>>& point_masses) {
        const Eigen::Index n = static_cast<Eigen::Index>(node_dofs * mesh.node_count());
        gravity_force.setZero(n);
        add_consistent_force(gravity, mesh, elements, gravity_force);
        for (const auto& m : point_masses)
            gravity_force.template segment<dim>(node_dofs * *mesh.index_of(m.node_id)) += m.weight(gravity.g);
        distributed_unit_forces.clear();
        for (const auto& load : distributed_loads) {
            vector unit = vector::Zero(n);
            add_consistent_force(load, mesh, elements, unit);
            distributed_unit_forces.push_back(std::move(unit));
        }
        for (auto& load : line_loads) load.rebuild(mesh, elements);
    }

    /// Q = load_factor (Q_g + distributed loads + point forces + line loads + point loads) at (t, q, q_dot).
    void forces(const line_mesh<scalar>& mesh, scalar load_factor, scalar t, const vector& q, const vector& q_dot,
                vector& Q) const {
        Q = gravity_force;
        for (std::size_t k = 0; k < distributed_loads.size(); ++k)
            Q += distributed_loads[k].time_factor(t) * distributed_unit_forces[k];
        for (const auto& f : point_forces) {
            const std::size_t j = *mesh.index_of(f.node_id);
            Q.template segment<dim>(node_dofs * j) += f.position_force(t, q.template segment<dim>(node_dofs * j + dim));
        }
        for (const auto& load : line_loads) load.add_forces(mesh, t, q, q_dot, Q);
        nodal_state<scalar, dim> F;
        for (const auto& load : point_loads) {
            const Eigen::Index j = static_cast<Eigen::Index>(node_dofs * *mesh.index_of(load.node_id()));
            load.force(t, q.template segment<node_dofs>(j), F);
            Q.template segment<node_dofs>(j) += F;
        }
        if (load_factor != scalar(1)) Q *= load_factor;
    }

    /// A += c_K K_load, K_load = -dQ_follower/dq on each follower force's (position, slope) block of its node
    /// (see point_loads.hpp); its symmetric part when `symmetric` (only the upper half of it when A is `upper`).
    void add_follower_stiffness(const line_mesh<scalar>& mesh, scalar load_factor, scalar t, const vector& q,
                                scalar c_K, bool symmetric, bool upper, sparse_matrix& A) const {
        if constexpr (dim == 2) {  // no follower forces in space
            if (c_K == scalar(0)) return;
            for (const auto& f : point_forces) {
                if (f.frame != force_frame::tangent) continue;
                const std::size_t j = *mesh.index_of(f.node_id);
                const Eigen::Matrix<scalar, 2, 2> block =
                    f.follower_stiffness(t, q.template segment<2>(4 * j + 2), c_K * load_factor);
                for (int r = 0; r < 2; ++r)
                    for (int c = 0; c < 2; ++c) {
                        if (symmetric) {  // the block sits above the diagonal (position rows, slope columns)
                            A.valuePtr()[assembler_type::slot_of(A, 4 * j + r, 4 * j + 2 + c)] += block(r, c) / 2;
                            if (!upper)
                                A.valuePtr()[assembler_type::slot_of(A, 4 * j + 2 + c, 4 * j + r)] += block(r, c) / 2;
                        } else {
                            A.valuePtr()[assembler_type::slot_of(A, 4 * j + r, 4 * j + 2 + c)] += block(r, c);
                        }
                    }
            }
        } else {
            (void)mesh, (void)load_factor, (void)t, (void)q, (void)c_K, (void)symmetric, (void)upper, (void)A;
        }
    }

    /// A += load_factor (c_K K + c_D D) of the line loads added as types (their symmetric part when
    /// `symmetric` or `upper`, then only the upper half of it if `upper`).
    void add_line_load_tangents(const line_mesh<scalar>& mesh, scalar load_factor, scalar t, const vector& q,
                                const vector& q_dot, scalar c_D, scalar c_K, bool symmetric, bool upper,
                                sparse_matrix& A) const {
        for (const auto& load : line_loads) {
            if (!load.has_tangent()) continue;
            load.add_tangents(mesh, t, q, q_dot, load_factor * c_D, load_factor * c_K,
                              [&](std::size_t i, const typename line_load_type::element_matrix& Ae) {
                                  if (upper || symmetric)
                                      assembler_type::scatter_symmetric(i, Ae, upper, A);
                                  else
                                      assembler_type::scatter(i, Ae, A);
                              });
        }
    }

    /// True if a line load added as a type has a mass (loads/line_load.hpp: mass()), so that M depends on q.
    bool has_line_mass() const {
        for (const auto& load : line_loads)
            if (load.has_mass()) return true;
        return false;
    }
    /// A += c_M Int S^T Ma(q) S ds of the line loads with a mass (not scaled by the load factor: a mass is not a
    /// load), symmetric, in the upper half only if `upper`.
    void add_line_load_masses(const line_mesh<scalar>& mesh, const vector& q, scalar c_M, bool upper,
                              sparse_matrix& A) const {
        for (const auto& load : line_loads)
            if (load.has_mass())
                load.add_mass_matrices(mesh, q, c_M,
                                       [&](std::size_t i, const typename line_load_type::element_matrix& Me) {
                                           assembler_type::scatter_symmetric(i, Me, upper, A);
                                       });
    }
    /// out += Int S^T Ma(q) S ds v of the line loads with a mass.
    void add_line_load_mass_times(const line_mesh<scalar>& mesh, const vector& q, const vector& v, vector& out) const {
        for (const auto& load : line_loads)
            if (load.has_mass()) load.add_mass_times(mesh, q, v, out);
    }

    /// A += load_factor c_K K of the point loads added as types (their symmetric part when `symmetric` or
    /// `upper`, then only the upper half of it if `upper`).
    void add_point_load_stiffness(const line_mesh<scalar>& mesh, scalar load_factor, scalar t, const vector& q,
                                  scalar c_K, bool symmetric, bool upper, sparse_matrix& A) const {
        line_tangent<scalar, dim> K;
        for (const auto& load : point_loads) {
            if (!load.has_stiffness()) continue;
            const std::size_t j = *mesh.index_of(load.node_id());
            load.stiffness(t, q.template segment<node_dofs>(static_cast<Eigen::Index>(node_dofs * j)), K);
            assembler_type::scatter_node_block(j, K, load_factor * c_K, symmetric || upper, upper, A);
        }
    }

    /// True if a point force or a point load acts on the node.
    bool loads_node(std::size_t node_id) const {
        for (const auto& f : point_forces)
            if (f.node_id == node_id) return true;
        for (const auto& load : point_loads)
            if (load.node_id() == node_id) return true;
        return false;
    }
};

}  // namespace aancf

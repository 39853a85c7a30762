#pragma once
/// @file model_check.hpp
/// Validation of a cable model before a run (check_model): the shapes of the constraints' results, the rank
/// of the constraint Jacobian (which names contradictory or redundant supports), the start's constraint
/// violation, and for a static solve the tension a pure cable needs. cable_problem::check_model calls it.
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/element/quadrature.hpp"
#include "aancf/model/constraints.hpp"

namespace aancf {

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

/// Throws std::invalid_argument if constraint c returned from `what` (evaluate or acceleration_rhs) values
/// (phi or gamma) or a Jacobian of the wrong shape, or NaN or infinity; node_dofs coordinates per node.
template <class Scalar, class Vector>
void check_constraint_shape(const node_constraint<Scalar>& c, int node_dofs, const Vector& values,
                            const typename node_constraint<Scalar>::matrix* jacobian, const char* what) {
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
        throw std::invalid_argument("cable_problem: constraint '" + c.name + "' returned NaN or infinity from " + what);
}

/// The first row of each constraint in Phi (they are stacked in the order they were added).
template <class Problem>
std::vector<Eigen::Index> constraint_first_rows(const Problem& problem) {
    std::vector<Eigen::Index> first;
    Eigen::Index row = 0;
    for (const auto& c : problem.constraint_list()) {
        first.push_back(row);
        row += c.rows;
    }
    return first;
}

/// See check_model(): the rank of Phi_q built constraint by constraint, naming the first dependent set.
template <class Problem>
void check_constraint_rank(const Problem& problem, const typename Problem::vector& phi,
                           const typename Problem::sparse_matrix& jacobian, const model_check_options& options) {
    using scalar = typename Problem::scalar;
    using vector = typename Problem::vector;
    using dense = Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic>;
    const auto& constraints = problem.constraint_list();
    const std::vector<Eigen::Index> first_row = constraint_first_rows(problem);
    const Eigen::Index dofs = problem.dofs();
    const dense full = dense(jacobian);
    dense accepted(0, dofs);
    for (std::size_t c = 0; c < constraints.size(); ++c) {
        dense rows = full.middleRows(first_row[c], constraints[c].rows);
        for (Eigen::Index r = 0; r < rows.rows(); ++r) {
            const scalar norm = rows.row(r).norm();
            if (!(norm > 0))
                throw std::invalid_argument("cable_problem::check_model: row " + std::to_string(r) + " of '" +
                                            constraints[c].name + "' has a zero Jacobian (it constrains nothing)");
            rows.row(r) /= norm;
        }
        dense stacked(accepted.rows() + rows.rows(), dofs);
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
            for (std::size_t id : constraints[other].node_ids)
                if (std::find(constraints[c].node_ids.begin(), constraints[c].node_ids.end(), id) !=
                    constraints[c].node_ids.end()) {
                    involved.push_back(other);
                    break;
                }
        involved.push_back(c);
        Eigen::Index group_rows = 0;
        for (std::size_t k : involved) group_rows += constraints[k].rows;
        dense group(group_rows, dofs);
        vector group_phi(group_rows);
        Eigen::Index row = 0;
        for (std::size_t k : involved) {
            group.middleRows(row, constraints[k].rows) = full.middleRows(first_row[k], constraints[k].rows);
            group_phi.segment(row, constraints[k].rows) = phi.segment(first_row[k], constraints[k].rows);
            row += constraints[k].rows;
        }
        // the smallest change dq with group dq = -phi; a residual left means no dq satisfies all of them
        const vector step = group.completeOrthogonalDecomposition().solve(-group_phi);
        const scalar residual = (group * step + group_phi).template lpNorm<Eigen::Infinity>();
        std::ostringstream message;
        message.precision(6);
        message << "cable_problem::check_model: ";
        if (involved.size() == 1) {
            message << "the rows of '" << constraints[c].name << "' are linearly dependent";
        } else {
            message << "'" << constraints[c].name << "' repeats conditions of ";
            for (std::size_t k = 0; k + 1 < involved.size(); ++k)
                message << (k ? ", " : "") << "'" << constraints[involved[k]].name << "'";
        }
        message << " on node";
        if (constraints[c].node_ids.size() > 1) message << "s";
        for (std::size_t id : constraints[c].node_ids) message << " " << id;
        if (residual > options.constraint_tolerance)
            message << ": they are contradictory (no configuration satisfies them all; they disagree by " << residual
                    << ")";
        else
            message << ": they are redundant (the same condition twice makes Phi_q rank-deficient); remove one";
        if (involved.size() == 1 && constraints.size() > 1 && accepted.rows() > 0)
            message << " (or depend on the constraints added before it)";
        throw std::invalid_argument(message.str());
    }
}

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
template <class Problem>
void check_model(const Problem& problem, typename Problem::scalar t, const typename Problem::vector& q,
                 model_purpose purpose = model_purpose::dynamic, const model_check_options& options = {}) {
    using scalar = typename Problem::scalar;
    using vector = typename Problem::vector;
    constexpr int node_dofs = Problem::node_dofs, element_dofs = Problem::element_dofs;
    const auto& constraints = problem.constraint_list();
    const auto& mesh = problem.mesh();
    const auto& elements = problem.elements();
    const std::vector<Eigen::Index> first_row = constraint_first_rows(problem);
    problem.check_size(q, "q");
    if (!q.allFinite()) throw std::invalid_argument("cable_problem::check_model: q contains NaN or infinity");
    const vector q_dot = vector::Zero(problem.dofs());
    vector gamma;
    problem.constraint_acceleration_rhs(t, q, q_dot, gamma);  // shapes of gamma
    vector phi;
    typename Problem::sparse_matrix jacobian = problem.constraint_jacobian_pattern();
    problem.constraints(t, q, phi, jacobian);  // shapes of phi and the Jacobian
    check_constraint_rank(problem, phi, jacobian, options);
    for (std::size_t c = 0; c < constraints.size(); ++c) {
        const scalar violation = phi.segment(first_row[c], constraints[c].rows).template lpNorm<Eigen::Infinity>();
        if (!(violation <= options.constraint_tolerance)) {
            std::ostringstream message;
            message.precision(6);
            message << "cable_problem::check_model: the state at t = " << t << " s violates " << constraints[c].name
                    << " by " << violation << " (max |Phi|, in its units: m for positions; tolerance "
                    << options.constraint_tolerance << "); phi = ["
                    << phi.segment(first_row[c], constraints[c].rows).transpose() << "]";
            throw std::invalid_argument(message.str());
        }
    }
    if (purpose == model_purpose::static_equilibrium && problem.properties().pure_cable()) {
        const auto rule = gauss_legendre_unit<scalar>(problem.orders().axial);
        for (std::size_t i = 0; i < elements.size(); ++i)
            for (scalar point : rule.points) {
                const scalar x = point * mesh.element_length(i);
                const scalar strain = elements[i].axial_strain_at(q.template segment<element_dofs>(node_dofs * i), x);
                if (!(strain > 0)) {
                    std::ostringstream message;
                    message.precision(6);
                    message << "cable_problem::check_model: a pure cable (EI = 0) has no stiffness across a slack "
                               "element, so its static problem is singular there: element "
                            << i << " (s = " << mesh.element_start(i) + x << " m) has axial strain " << strain
                            << " <= 0 in the starting configuration; start from a stretched one (a pre-stretch, "
                               "or supports farther apart than its length) or give EI > 0";
                    throw std::invalid_argument(message.str());
                }
            }
    }
}

}  // namespace aancf

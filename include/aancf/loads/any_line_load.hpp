#pragma once
/// @file any_line_load.hpp
/// A line load of any type (line_load.hpp) behind one interface, so that cable_problem holds the loads a user
/// adds in one list without knowing their types (and its compiled instances, instances/, stay the ones they
/// are). The erasure costs one virtual call per load and evaluation; the loop over elements and Gauss points
/// runs in the load's own code, inlined.
///
/// The load's own code (model<L> below) integrates it with integrate_line_load, or, for a dead load with
/// add_reference_force, caches its consistent force per mesh (rebuild) and scales it by its time_factor; a load
/// with a mass (an added mass) gives its element mass matrices and M_e v with integrate_line_load_mass.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/assembly/cable_element.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/io/state_stream.hpp"
#include "aancf/loads/line_load.hpp"
#include "aancf/mesh/line_mesh.hpp"

namespace aancf {

/// Adds L's consistent (reference) force of every element into `out` (the cable's vector, node_dofs per node).
template <class L, class Element, class Vector>
void add_consistent_force(const L& load, const line_mesh<typename Element::scalar_type>& mesh,
                          const std::vector<Element>& elements, Vector& out) {
    constexpr int dim = detail::element_dimension<Element>::value;
    for (std::size_t i = 0; i < elements.size(); ++i)
        load.add_reference_force(elements[i], mesh.element_start(i), mesh.element_length(i),
                                 out.template segment<4 * dim>(static_cast<Eigen::Index>(2 * dim * i)));
}

/// One line load of any type, for a cable of elements of type Element.
template <class Element>
class any_line_load {
public:
    using scalar = typename Element::scalar_type;
    static constexpr int dim = detail::element_dimension<Element>::value;
    static constexpr int node_dofs = 2 * dim, element_dofs = 4 * dim;
    using vector = Eigen::Matrix<scalar, Eigen::Dynamic, 1>;
    using element_vector = Eigen::Matrix<scalar, element_dofs, 1>;
    using element_matrix = Eigen::Matrix<scalar, element_dofs, element_dofs>;
    /// Receives element i's block c_K K_e + c_D D_e of the load (to scatter it into the iteration matrix).
    using block_sink = std::function<void(std::size_t, const element_matrix&)>;

    template <class L, class = std::enable_if_t<!std::is_same_v<std::decay_t<L>, any_line_load>>>
    any_line_load(L load)
        : self_(std::make_unique<model<std::decay_t<L>>>(std::move(load))),
          has_mass_(line_load_has_mass_v<std::decay_t<L>, scalar, dim>) {
        static_assert((check_line_load<std::decay_t<L>, scalar, dim>(), true));
    }
    any_line_load(const any_line_load& other) : self_(other.self_->clone()), has_mass_(other.has_mass_) {}
    any_line_load& operator=(const any_line_load& other) {
        if (this != &other) self_ = other.self_->clone(), has_mass_ = other.has_mass_;
        return *this;
    }
    any_line_load(any_line_load&&) noexcept = default;
    any_line_load& operator=(any_line_load&&) noexcept = default;

    /// Recomputes what the load caches per mesh (a dead load's consistent force).
    void rebuild(const line_mesh<scalar>& mesh, const std::vector<Element>& elements) {
        self_->rebuild(mesh, elements);
    }
    /// Q += the load's generalised force at (t, q, q_dot).
    void add_forces(const line_mesh<scalar>& mesh, scalar t, const vector& q, const vector& q_dot, vector& Q) const {
        self_->add_forces(mesh, t, q, q_dot, Q);
    }
    /// True if the load has a stiffness or a damping (else add_tangents gives nothing).
    bool has_tangent() const { return self_->has_tangent(); }
    /// True if that tangent is not symmetric (line_load.hpp: symmetric_tangent()).
    bool has_nonsymmetric_tangent() const { return self_->has_nonsymmetric_tangent(); }
    /// Gives each element's c_K K_e + c_D D_e to `add`.
    void add_tangents(const line_mesh<scalar>& mesh, scalar t, const vector& q, const vector& q_dot, scalar c_D,
                      scalar c_K, const block_sink& add) const {
        self_->add_tangents(mesh, t, q, q_dot, c_D, c_K, add);
    }
    bool has_potential() const { return self_->has_potential(); }
    /// True if the load says what power it dissipates (dissipated_power).
    bool has_dissipation() const { return self_->has_dissipation(); }
    /// Int V ds at (t, q) [J] (0 for a load without a potential).
    scalar potential(const line_mesh<scalar>& mesh, scalar t, const vector& q) const {
        return self_->potential(mesh, t, q);
    }
    /// Int P ds at (t, q, q_dot) [W] (0 for a load without dissipated_power).
    scalar dissipated_power(const line_mesh<scalar>& mesh, scalar t, const vector& q, const vector& q_dot) const {
        return self_->dissipated_power(mesh, t, q, q_dot);
    }
    /// True if the load has a mass (line_load.hpp: mass()); a flag, read without a virtual call.
    bool has_mass() const { return has_mass_; }
    /// Gives each element's c_M M_e = c_M Int S^T Ma S ds at q to `add` (nothing for a load without a mass).
    void add_mass_matrices(const line_mesh<scalar>& mesh, const vector& q, scalar c_M, const block_sink& add) const {
        self_->add_mass_matrices(mesh, q, c_M, add);
    }
    /// out += M_load(q) v (nothing for a load without a mass).
    void add_mass_times(const line_mesh<scalar>& mesh, const vector& q, const vector& v, vector& out) const {
        self_->add_mass_times(mesh, q, v, out);
    }
    /// Int l.mass_power ds at (q, q_dot) [W] (0 for a load without it).
    scalar mass_power(const line_mesh<scalar>& mesh, const vector& q, const vector& q_dot) const {
        return self_->mass_power(mesh, q, q_dot);
    }
    bool has_state() const { return self_->has_state(); }
    void save_state(state_writer& out) const { self_->save_state(out); }
    void load_state(state_reader& in) { self_->load_state(in); }
    /// The load itself if it is an L, else null.
    template <class L>
    const L* target() const {
        const auto* m = dynamic_cast<const model<L>*>(self_.get());
        return m ? &m->load : nullptr;
    }

private:
    struct concept_base {
        virtual ~concept_base() = default;
        virtual std::unique_ptr<concept_base> clone() const = 0;
        virtual void rebuild(const line_mesh<scalar>&, const std::vector<Element>&) = 0;
        virtual void add_forces(const line_mesh<scalar>&, scalar, const vector&, const vector&, vector&) const = 0;
        virtual bool has_tangent() const = 0;
        virtual bool has_nonsymmetric_tangent() const = 0;
        virtual void add_tangents(const line_mesh<scalar>&, scalar, const vector&, const vector&, scalar, scalar,
                                  const block_sink&) const = 0;
        virtual bool has_potential() const = 0;
        virtual bool has_dissipation() const = 0;
        virtual scalar potential(const line_mesh<scalar>&, scalar, const vector&) const = 0;
        virtual scalar dissipated_power(const line_mesh<scalar>&, scalar, const vector&, const vector&) const = 0;
        virtual void add_mass_matrices(const line_mesh<scalar>&, const vector&, scalar, const block_sink&) const = 0;
        virtual void add_mass_times(const line_mesh<scalar>&, const vector&, const vector&, vector&) const = 0;
        virtual scalar mass_power(const line_mesh<scalar>&, const vector&, const vector&) const = 0;
        virtual bool has_state() const = 0;
        virtual void save_state(state_writer&) const = 0;
        virtual void load_state(state_reader&) = 0;
    };

    template <class L>
    struct model final : concept_base {
        static constexpr bool dead = line_load_has_reference_force_v<L, Element>;
        L load;
        line_load_rules<scalar> rules;
        vector reference;  ///< a dead load's consistent force per mesh (time factor 1)

        explicit model(L l) : load(std::move(l)), rules(make_line_load_rules<L, scalar, dim>(load)) {}
        std::unique_ptr<concept_base> clone() const override { return std::make_unique<model>(*this); }

        void rebuild(const line_mesh<scalar>& mesh, const std::vector<Element>& elements) override {
            if constexpr (dead) {
                reference.setZero(static_cast<Eigen::Index>(node_dofs * mesh.node_count()));
                add_consistent_force(load, mesh, elements, reference);
            }
        }
        /// Integrates `terms` over every element at (t, q, q_dot); `per_element(i, Qe, Ae)` after each.
        template <class PerElement>
        void each_element(const line_mesh<scalar>& mesh, scalar t, const vector& q, const vector& q_dot,
                          line_load_element_terms<scalar, dim> terms, PerElement&& per_element) const {
            element_vector Qe;
            element_matrix Ae;
            line_load_shapes<scalar> shapes, smooth_shapes;  // computed once per element length
            for (std::size_t i = 0; i < mesh.element_count(); ++i) {
                const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
                if (terms.force) Qe.setZero(), terms.force = &Qe;
                if (terms.tangent) Ae.setZero(), terms.tangent = &Ae;
                integrate_line_load(load, rules, mesh.element_start(i), mesh.element_length(i), t,
                                    q.template segment<element_dofs>(base), q_dot.template segment<element_dofs>(base),
                                    terms, shapes, smooth_shapes);
                per_element(i, Qe, Ae);
            }
        }
        void add_forces(const line_mesh<scalar>& mesh, scalar t, const vector& q, const vector& q_dot,
                        vector& Q) const override {
            if constexpr (!line_load_has_force_v<L, scalar, dim>) {
                (void)mesh, (void)t, (void)q, (void)q_dot, (void)Q;  // a mass only
            } else if constexpr (dead) {
                if constexpr (line_load_has_time_factor_v<L, scalar>)
                    Q += load.time_factor(t) * reference;
                else
                    Q += reference;
            } else {
                element_vector scratch;
                line_load_element_terms<scalar, dim> terms;
                terms.force = &scratch;
                each_element(mesh, t, q, q_dot, terms,
                             [&](std::size_t i, const element_vector& Qe, const element_matrix&) {
                                 Q.template segment<element_dofs>(static_cast<Eigen::Index>(node_dofs * i)) += Qe;
                             });
            }
        }
        bool has_tangent() const override {
            return line_load_has_stiffness_v<L, scalar, dim> || line_load_has_damping_v<L, scalar, dim>;
        }
        bool has_nonsymmetric_tangent() const override {
            return line_load_tangent_is_nonsymmetric<L, scalar, dim>(load);
        }
        void add_tangents(const line_mesh<scalar>& mesh, scalar t, const vector& q, const vector& q_dot, scalar c_D,
                          scalar c_K, const block_sink& add) const override {
            if (!has_tangent()) return;
            element_matrix scratch;
            line_load_element_terms<scalar, dim> terms;
            terms.tangent = &scratch;
            terms.c_D = c_D;
            terms.c_K = c_K;
            each_element(mesh, t, q, q_dot, terms,
                         [&](std::size_t i, const element_vector&, const element_matrix& Ae) { add(i, Ae); });
        }
        bool has_potential() const override { return line_load_has_potential_v<L, scalar, dim>; }
        bool has_dissipation() const override { return line_load_has_dissipation_v<L, scalar, dim>; }
        scalar potential(const line_mesh<scalar>& mesh, scalar t, const vector& q) const override {
            scalar sum = 0;
            line_load_element_terms<scalar, dim> terms;
            terms.potential = &sum;
            if constexpr (line_load_has_potential_v<L, scalar, dim>)
                each_element(mesh, t, q, vector::Zero(q.size()), terms, [](auto&&...) {});
            return sum;
        }
        scalar dissipated_power(const line_mesh<scalar>& mesh, scalar t, const vector& q,
                                const vector& q_dot) const override {
            scalar sum = 0;
            line_load_element_terms<scalar, dim> terms;
            terms.dissipated_power = &sum;
            if constexpr (line_load_has_dissipation_v<L, scalar, dim>)
                each_element(mesh, t, q, q_dot, terms, [](auto&&...) {});
            return sum;
        }
        /// Element i's M_e (line_load_mass_terms `terms` with its v and product pointing into the element's
        /// part) for every element, `per_element(i, Me, product)` after each.
        template <class PerElement>
        void each_element_mass(const line_mesh<scalar>& mesh, const vector& q, const vector* v, scalar c_M,
                               bool with_matrix, PerElement&& per_element) const {
            if constexpr (line_load_has_mass_v<L, scalar, dim>) {
                element_matrix Me;
                element_vector ve, product;
                line_load_mass_terms<scalar, dim> terms;
                line_load_shapes<scalar> shapes;  // computed once per element length
                terms.c_M = c_M;
                if (with_matrix) terms.matrix = &Me;
                if (v) terms.v = &ve, terms.product = &product;
                for (std::size_t i = 0; i < mesh.element_count(); ++i) {
                    const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
                    if (with_matrix) Me.setZero();
                    if (v) ve = v->template segment<element_dofs>(base), product.setZero();
                    integrate_line_load_mass(load, rules.full, mesh.element_start(i), mesh.element_length(i),
                                             q.template segment<element_dofs>(base), terms, shapes);
                    per_element(i, Me, product);
                }
            } else {
                (void)mesh, (void)q, (void)v, (void)c_M, (void)with_matrix, (void)per_element;
            }
        }
        void add_mass_matrices(const line_mesh<scalar>& mesh, const vector& q, scalar c_M,
                               const block_sink& add) const override {
            each_element_mass(mesh, q, nullptr, c_M, true,
                              [&](std::size_t i, const element_matrix& Me, const element_vector&) { add(i, Me); });
        }
        void add_mass_times(const line_mesh<scalar>& mesh, const vector& q, const vector& v,
                            vector& out) const override {
            each_element_mass(mesh, q, &v, scalar(1), false,
                              [&](std::size_t i, const element_matrix&, const element_vector& product) {
                                  out.template segment<element_dofs>(static_cast<Eigen::Index>(node_dofs * i)) +=
                                      product;
                              });
        }
        scalar mass_power(const line_mesh<scalar>& mesh, const vector& q, const vector& q_dot) const override {
            scalar sum = 0;
            line_load_element_terms<scalar, dim> terms;
            terms.mass_power = &sum;
            if constexpr (line_load_has_mass_power_v<L, scalar, dim>)
                each_element(mesh, scalar(0), q, q_dot, terms, [](auto&&...) {});
            return sum;
        }
        bool has_state() const override { return has_policy_state_v<L>; }
        void save_state(state_writer& out) const override { save_policy_state(load, out); }
        void load_state(state_reader& in) override { load_policy_state(load, in); }
    };

    std::unique_ptr<concept_base> self_;
    bool has_mass_ = false;
};

}  // namespace aancf

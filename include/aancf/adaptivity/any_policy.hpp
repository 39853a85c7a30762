#pragma once
/// @file any_policy.hpp
/// Type-erased adaptivity policies, for programs that choose the estimator, marker and merge rule at run time
/// (from options or a scenario file) without compiling every combination: one adaptive_driver<any_estimator<P>,
/// any_marker<P>, any_merge_rule> serves them all. The cost is one virtual call per check.
///
///     aancf::any_estimator<problem_type> estimator = aancf::curvature_jump_estimator{};
///     aancf::any_marker<problem_type> marker = aancf::tolerance_marker(1e-3);
///     aancf::any_merge_rule rule = aancf::continuity_merge<double>();
///     aancf::adaptive_driver driver(std::move(estimator), std::move(marker), std::move(rule), rules);
///
/// An estimator without merged_indicator() gives +infinity for every pair (no merges); one without
/// split_fraction() gives 0.5; merged_at_least_pair() and merge_ceiling() forward what the wrapped policy declares
/// (false and +infinity where it declares nothing). save_state / load_state (policy_state.hpp) forward to the
/// wrapped policy, and do nothing for one without a state.
#include <functional>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"
#include "aancf/adaptivity/markers.hpp"
#include "aancf/adaptivity/merge_rules.hpp"
#include "aancf/adaptivity/policy_state.hpp"

namespace aancf {

template <class Problem>
class any_estimator {
public:
    using context = adaptation_context<Problem>;

    template <class E, class = std::enable_if_t<!std::is_same_v<std::decay_t<E>, any_estimator>>>
    any_estimator(E estimator) : self_(std::make_unique<model<E>>(std::move(estimator))) {
        static_assert((check_estimator<E, Problem>(), true));
    }
    any_estimator(const any_estimator& other) : self_(other.self_->clone()) {}
    any_estimator(any_estimator&&) noexcept = default;
    any_estimator& operator=(any_estimator other) noexcept {
        self_ = std::move(other.self_);
        return *this;
    }

    void indicators(const context& ctx, std::vector<double>& eta) { self_->indicators(ctx, eta); }
    double merged_indicator(const context& ctx, std::size_t i, const std::vector<double>& eta) {
        return self_->merged_indicator(ctx, i, eta);
    }
    bool merged_at_least_pair() const { return self_->merged_at_least_pair(); }
    double split_fraction(const context& ctx, std::size_t i) { return self_->split_fraction(ctx, i); }
    double global_estimate(const std::vector<double>& eta) const { return self_->global_estimate(eta); }
    void save_state(state_writer& out) const { self_->save_state(out); }
    void load_state(state_reader& in) { self_->load_state(in); }
    /// The wrapped estimator, if it is an E.
    template <class E>
    const E* target() const {
        const auto* m = dynamic_cast<const model<E>*>(self_.get());
        return m ? &m->estimator : nullptr;
    }

private:
    struct concept_t {
        virtual ~concept_t() = default;
        virtual void indicators(const context&, std::vector<double>&) = 0;
        virtual double merged_indicator(const context&, std::size_t, const std::vector<double>&) = 0;
        virtual bool merged_at_least_pair() const = 0;
        virtual double split_fraction(const context&, std::size_t) = 0;
        virtual double global_estimate(const std::vector<double>&) const = 0;
        virtual void save_state(state_writer&) const = 0;
        virtual void load_state(state_reader&) = 0;
        virtual std::unique_ptr<concept_t> clone() const = 0;
    };
    template <class E>
    struct model final : concept_t {
        explicit model(E e) : estimator(std::move(e)) {}
        void indicators(const context& ctx, std::vector<double>& eta) override { estimator.indicators(ctx, eta); }
        double merged_indicator(const context& ctx, std::size_t i, const std::vector<double>& eta) override {
            if constexpr (estimator_predicts_merges_v<E, Problem>)
                return estimator.merged_indicator(ctx, i, eta);
            else
                return std::numeric_limits<double>::infinity();
        }
        bool merged_at_least_pair() const override { return merged_at_least_pair_of(estimator); }
        double split_fraction(const context& ctx, std::size_t i) override {
            if constexpr (estimator_splits_v<E, Problem>)
                return estimator.split_fraction(ctx, i);
            else
                return 0.5;
        }
        double global_estimate(const std::vector<double>& eta) const override {
            return global_estimate_of(estimator, eta);
        }
        void save_state(state_writer& out) const override { save_policy_state(estimator, out); }
        void load_state(state_reader& in) override { load_policy_state(estimator, in); }
        std::unique_ptr<concept_t> clone() const override { return std::make_unique<model>(estimator); }
        E estimator;
    };
    std::unique_ptr<concept_t> self_;
};

template <class Problem>
class any_marker {
public:
    using context = adaptation_context<Problem>;

    template <class M, class = std::enable_if_t<!std::is_same_v<std::decay_t<M>, any_marker>>>
    any_marker(M marker) : self_(std::make_unique<model<M>>(std::move(marker))) {
        static_assert((check_marker<M, Problem>(), true));
    }
    any_marker(const any_marker& other) : self_(other.self_->clone()) {}
    any_marker(any_marker&&) noexcept = default;
    any_marker& operator=(any_marker other) noexcept {
        self_ = std::move(other.self_);
        return *this;
    }

    mark_proposal propose(const context& ctx, const indicator_set& eta) { return self_->propose(ctx, eta); }
    double merge_ceiling(std::size_t element_count) const { return self_->merge_ceiling(element_count); }
    void save_state(state_writer& out) const { self_->save_state(out); }
    void load_state(state_reader& in) { self_->load_state(in); }

private:
    struct concept_t {
        virtual ~concept_t() = default;
        virtual mark_proposal propose(const context&, const indicator_set&) = 0;
        virtual double merge_ceiling(std::size_t) const = 0;
        virtual void save_state(state_writer&) const = 0;
        virtual void load_state(state_reader&) = 0;
        virtual std::unique_ptr<concept_t> clone() const = 0;
    };
    template <class M>
    struct model final : concept_t {
        explicit model(M m) : marker(std::move(m)) {}
        mark_proposal propose(const context& ctx, const indicator_set& eta) override {
            return marker.propose(ctx, eta);
        }
        double merge_ceiling(std::size_t element_count) const override {
            return merge_ceiling_of(marker, element_count);
        }
        void save_state(state_writer& out) const override { save_policy_state(marker, out); }
        void load_state(state_reader& in) override { load_policy_state(marker, in); }
        std::unique_ptr<concept_t> clone() const override { return std::make_unique<model>(marker); }
        M marker;
    };
    std::unique_ptr<concept_t> self_;
};

/// Any merge rule (a type with `bool allows(const merge_candidate<double>&) const`).
class any_merge_rule {
public:
    template <class R, class = std::enable_if_t<!std::is_same_v<std::decay_t<R>, any_merge_rule>>>
    any_merge_rule(R rule) {
        static_assert((check_merge_rule<R>(), true));
        allows_ = [rule = std::move(rule)](const merge_candidate<double>& c) { return rule.allows(c); };
    }
    any_merge_rule() : any_merge_rule(plain_merge{}) {}
    bool allows(const merge_candidate<double>& c) const { return allows_(c); }

private:
    std::function<bool(const merge_candidate<double>&)> allows_;
};

}  // namespace aancf

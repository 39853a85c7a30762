#pragma once
/// @file look_ahead.hpp
/// An estimator that also looks ahead (THEORY.md section 6): the error of a dynamic run is made where the
/// cable is about to bend as much as where it bends now, so an element should be divided before it bends.
/// look_ahead<E> evaluates the estimator E on the state and on its Taylor prediction a time tau ahead,
///
///     q~ = q + tau q_dot + tau^2/2 q_dd,   q~_dot = q_dot + tau q_dd,                         (6.3)
///
/// and takes the larger indicator of each element (and of each merged pair). The prediction costs nothing
/// but a second evaluation of E: the rates are in the state. split_fraction() is E's on the present state.
///
///     aancf::look_ahead<aancf::curvature_jump_estimator> estimator({}, 0.05);   // 50 ms ahead
///
/// It keeps two copies of E (one for each state), so a stateful E sees each state's history separately.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

template <class Estimator>
class look_ahead {
public:
    /// Throws std::invalid_argument unless tau is non-negative and finite [s]; tau = 0 is E itself.
    explicit look_ahead(Estimator estimator = Estimator{}, double tau = 0)
        : now_(estimator), ahead_(std::move(estimator)), tau_(tau) {
        require_non_negative(tau, "look_ahead", "tau", "s");
    }
    double tau() const { return tau_; }
    const Estimator& estimator() const { return now_; }

    template <class Problem>
    void indicators(const adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        check_estimator<Estimator, Problem>();
        now_.indicators(ctx, eta);
        if (!(tau_ > 0)) return;
        predicted_q_ = ctx.q + tau_ * ctx.q_dot + (tau_ * tau_ / 2) * ctx.q_ddot;
        predicted_q_dot_ = ctx.q_dot + tau_ * ctx.q_ddot;
        const adaptation_context<Problem> ahead{ctx.t + tau_, ctx.h, ctx.steps, ctx.problem, predicted_q_,
                                                predicted_q_dot_, ctx.q_ddot};
        ahead_.indicators(ahead, ahead_eta_);
        for (std::size_t i = 0; i < eta.size(); ++i) eta[i] = std::max(eta[i], ahead_eta_[i]);
    }

    template <class Problem, class E = Estimator, class = std::enable_if_t<estimator_predicts_merges_v<E, Problem>>>
    double merged_indicator(const adaptation_context<Problem>& ctx, std::size_t i, const std::vector<double>& eta) {
        const double now = now_.merged_indicator(ctx, i, eta);
        if (!(tau_ > 0)) return now;
        const adaptation_context<Problem> ahead{ctx.t + tau_, ctx.h, ctx.steps, ctx.problem, predicted_q_,
                                                predicted_q_dot_, ctx.q_ddot};
        return std::max(now, ahead_.merged_indicator(ahead, i, ahead_eta_));
    }

    template <class Problem, class E = Estimator, class = std::enable_if_t<estimator_splits_v<E, Problem>>>
    double split_fraction(const adaptation_context<Problem>& ctx, std::size_t i) {
        return now_.split_fraction(ctx, i);
    }

    double global_estimate(const std::vector<double>& eta) const { return global_estimate_of(now_, eta); }

private:
    Estimator now_, ahead_;
    double tau_;
    Eigen::VectorXd predicted_q_, predicted_q_dot_;
    std::vector<double> ahead_eta_;
};

}  // namespace aancf

#pragma once
/// @file look_ahead.hpp
/// An estimator that also looks ahead (THEORY.md section 6.3, Eq. 6.3): the error of a dynamic run is made where
/// the cable is about to bend as much as where it bends now, so an element should be divided before it bends.
/// look_ahead<E> evaluates the estimator E on the state and on its prediction a time tau ahead,
///
///     q~ = q + tau v + tau^2/2 a,   q~_dot = q_dot + tau a,                                      (6.3)
///
/// and takes the larger indicator of each element (and of each merged pair). The rates v and a are the
/// averages over the interval since the previous check on the same mesh, v = (q - q_prev) / Dt and
/// a = (q_dot - q_dot_prev) / Dt: an average filters the oscillations shorter than Dt (the stiff axial and
/// bending vibrations that an undamped cable keeps), whose instantaneous accelerations extrapolated over tau
/// would predict curvature that never comes and refine without end (measured: an undamped falling cable
/// grew to 845 elements with q_dd, 30 with the averages). On a state at rest (the initial adaptation) the
/// instantaneous q_dot and q_dd are used: nothing oscillates yet, and the accelerations are all there is to
/// see the coming motion by. After a mesh change the last check's q and q_dot are carried to the new mesh
/// by evaluating their cubics at the new nodes (exact: a divide's node lies inside an old element, a merge
/// keeps old nodes).
///
///     aancf::look_ahead<aancf::curvature_jump_estimator> estimator({}, 0.05);   // 50 ms ahead
///
/// It keeps two copies of E (one for each state), so a stateful E sees each state's history separately, and
/// the state of its last check (q, q_dot, t, the mesh's topology version): save_state / load_state
/// (policy_state.hpp) write and read that, and the two copies' states if E has one.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"
#include "aancf/adaptivity/policy_state.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/validation.hpp"

namespace aancf {

template <class Estimator>
class look_ahead {
public:
    /// Throws std::invalid_argument unless tau is non-negative and finite [s]; tau = 0 is E itself.
    explicit look_ahead(Estimator estimator = Estimator{}, double tau = 0)
        : now_(estimator), ahead_(std::move(estimator)), tau_(tau) {
        require_non_negative(tau, "look_ahead", "tau", "s");
    }
    /// The larger of two merged indicators each at least its pair's, of eta = the larger of both states' indicators
    bool merged_at_least_pair() const { return merged_at_least_pair_of(now_); }

    double tau() const { return tau_; }
    const Estimator& estimator() const { return now_; }

    template <class Problem>
    void indicators(const adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        static_assert((check_estimator<Estimator, Problem>(), true));
        now_.indicators(ctx, eta);
        predicted_ = tau_ > 0 && predict(ctx);
        remember(ctx);
        if (!predicted_) return;
        const adaptation_context<Problem> ahead{ctx.t + tau_,     ctx.h,     ctx.steps, ctx.problem, predicted_q_,
                                                predicted_q_dot_, ctx.q_ddot};
        ahead_.indicators(ahead, ahead_eta_);
        for (std::size_t i = 0; i < eta.size(); ++i) eta[i] = std::max(eta[i], ahead_eta_[i]);
    }

    template <class Problem, class E = Estimator, class = std::enable_if_t<estimator_predicts_merges_v<E, Problem>>>
    double merged_indicator(const adaptation_context<Problem>& ctx, std::size_t i, const std::vector<double>& eta) {
        const double now = now_.merged_indicator(ctx, i, eta);
        if (!predicted_) return now;
        const adaptation_context<Problem> ahead{ctx.t + tau_,     ctx.h,     ctx.steps, ctx.problem, predicted_q_,
                                                predicted_q_dot_, ctx.q_ddot};
        return std::max(now, ahead_.merged_indicator(ahead, i, ahead_eta_));
    }

    template <class Problem, class E = Estimator, class = std::enable_if_t<estimator_splits_v<E, Problem>>>
    double split_fraction(const adaptation_context<Problem>& ctx, std::size_t i) {
        return now_.split_fraction(ctx, i);
    }

    double global_estimate(const std::vector<double>& eta) const { return global_estimate_of(now_, eta); }

    /// The last check's state (policy_state.hpp); the prediction itself is scratch of a check.
    void save_state(state_writer& out) const {
        out.write_bool(has_last_);
        out.write_double(last_t_);
        out.write_size(last_topology_);
        out.write_vector(last_q_);
        out.write_vector(last_q_dot_);
        out.write_doubles(last_nodes_);
        save_policy_state(now_, out);
        save_policy_state(ahead_, out);
    }
    /// Throws state_stream_error if the sizes do not fit together.
    void load_state(state_reader& in) {
        has_last_ = in.read_bool("look_ahead has_last");
        last_t_ = in.read_double("look_ahead last_t");
        last_topology_ = in.read_size("look_ahead last_topology", ~std::uint64_t(0));
        last_q_ = in.read_vector("look_ahead last_q");
        last_q_dot_ = in.read_vector("look_ahead last_q_dot");
        last_nodes_ = in.read_doubles("look_ahead last_nodes");
        // 4 coordinates per node in the plane, 6 in space
        const auto per_node = [&](Eigen::Index n) { return last_q_.size() == n * Eigen::Index(last_nodes_.size()); };
        if (has_last_ &&
            (last_nodes_.size() < 2 || !(per_node(4) || per_node(6)) || last_q_dot_.size() != last_q_.size()))
            in.fail("look_ahead: the last check's state has " + std::to_string(last_q_.size()) + " coordinates for " +
                    std::to_string(last_nodes_.size()) + " nodes");
        for (std::size_t j = 1; has_last_ && j < last_nodes_.size(); ++j)
            if (!(last_nodes_[j] > last_nodes_[j - 1]))
                in.fail("look_ahead: the last check's nodes are not increasing");
        load_policy_state(now_, in);
        load_policy_state(ahead_, in);
    }

private:
    /// The prediction (6.3), if there is one: from the averaged rates since the last check on this mesh, or
    /// from the instantaneous ones on a state at rest.
    template <class Problem>
    bool predict(const adaptation_context<Problem>& ctx) {
        const double interval = ctx.t - last_t_;
        if (has_last_ && last_topology_ != ctx.problem.topology_version()) carry_to_mesh(ctx.mesh());
        if (has_last_ && last_q_.size() == ctx.q.size() && interval > 0) {
            velocity_ = (ctx.q - last_q_) / interval;
            acceleration_ = (ctx.q_dot - last_q_dot_) / interval;
        } else if (ctx.q_dot.isZero(0)) {
            velocity_ = ctx.q_dot;
            acceleration_ = ctx.q_ddot;
        } else {
            return false;
        }
        predicted_q_ = ctx.q + tau_ * velocity_ + (tau_ * tau_ / 2) * acceleration_;
        predicted_q_dot_ = ctx.q_dot + tau_ * acceleration_;
        return true;
    }

    template <class Problem>
    void remember(const adaptation_context<Problem>& ctx) {
        last_q_ = ctx.q;
        last_q_dot_ = ctx.q_dot;
        last_t_ = ctx.t;
        last_topology_ = ctx.problem.topology_version();
        last_nodes_.resize(ctx.mesh().node_count());
        for (std::size_t j = 0; j < last_nodes_.size(); ++j) last_nodes_[j] = ctx.mesh().node_at(j).s;
        has_last_ = true;
    }

    /// The last check's q and q_dot on `mesh`: their cubics evaluated at its nodes (both meshes sorted by s,
    /// one walk). A node outside the old mesh's span means another problem: the history is dropped.
    template <class Mesh>
    void carry_to_mesh(const Mesh& mesh) {
        const std::size_t old_elements = last_nodes_.size() - 1;
        const Eigen::Index node = last_q_.size() / static_cast<Eigen::Index>(last_nodes_.size());  // 4 or 6
        carried_q_.resize(node * static_cast<Eigen::Index>(mesh.node_count()));
        carried_q_dot_.resize(carried_q_.size());
        std::size_t e = 0;
        for (std::size_t j = 0; j < mesh.node_count(); ++j) {
            const double s = mesh.node_at(j).s;
            if (s < last_nodes_.front() || s > last_nodes_.back()) {
                has_last_ = false;
                return;
            }
            while (e + 1 < old_elements && s > last_nodes_[e + 1]) ++e;
            const double L = last_nodes_[e + 1] - last_nodes_[e];
            const auto shape = hermite_shape(s - last_nodes_[e], L);
            for (auto [from, to] : {std::pair<const Eigen::VectorXd*, Eigen::VectorXd*>{&last_q_, &carried_q_},
                                    {&last_q_dot_, &carried_q_dot_}}) {
                if (node == 4) {
                    carry_node<2>(*from, *to, e, j, shape);
                } else {
                    carry_node<3>(*from, *to, e, j, shape);
                }
            }
        }
        last_q_.swap(carried_q_);
        last_q_dot_.swap(carried_q_dot_);
    }

    /// Node j of `to` from the cubic of element e of `from` (Dim-dimensional nodes).
    template <int Dim, class Shape>
    static void carry_node(const Eigen::VectorXd& from, Eigen::VectorXd& to, std::size_t e, std::size_t j,
                           const Shape& shape) {
        constexpr int node = 2 * Dim;
        const auto element = from.template segment<2 * node>(static_cast<Eigen::Index>(node * e));
        to.template segment<Dim>(static_cast<Eigen::Index>(node * j)) = interpolate(shape.value, element);
        to.template segment<Dim>(static_cast<Eigen::Index>(node * j + Dim)) = interpolate(shape.dx, element);
    }

    Estimator now_, ahead_;
    double tau_;
    bool predicted_ = false;
    Eigen::VectorXd predicted_q_, predicted_q_dot_, velocity_, acceleration_;
    std::vector<double> ahead_eta_;
    // the last check's state (on the mesh of topology version last_topology_)
    Eigen::VectorXd last_q_, last_q_dot_, carried_q_, carried_q_dot_;
    std::vector<double> last_nodes_;  ///< its material coordinates
    double last_t_ = 0;
    std::size_t last_topology_ = 0;
    bool has_last_ = false;
};

}  // namespace aancf

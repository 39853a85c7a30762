#pragma once
/// @file policy_state.hpp
/// The state protocol of checkpoints and bit-exact restarts (docs/CHECKPOINT.md), and the optional state
/// requirement of the adaptivity policies (estimators, markers). Every part of a checkpoint saves and loads
/// its own state with these two members: the policies and the adaptive driver, the stepper
/// (hht_index3, whose restore needs the problem: after load_state, hht_index3::restart_from_checkpoint),
/// the simulation (simulation::restart_from_checkpoint then sets the state) and the programs' monitors. A
/// checkpoint is the sequence of its parts' states, each written by its owner. A policy that keeps
/// anything between checks that decides a later check's result (look_ahead: the last check's state)
/// provides both
///
///     void save_state(aancf::state_writer& out) const;   // everything that decides its future
///     void load_state(aancf::state_reader& in);          // the same, read back; throws state_stream_error
///
/// and a policy restored from them gives, from then on, bit for bit what the original gives. A policy whose
/// members are only scratch of the current check (bending_angle_estimator's angles, fraction_marker's
/// order) or caches recomputed identically from the mesh (recovery_estimator's fit plans) provides neither.
/// Merge rules are stateless by their requirement (a const `allows`). Having one of the two without the
/// other, or with another signature, stops the compiler with the message of check_policy_state.
///
///     struct my_estimator {
///         template <class P> void indicators(const aancf::adaptation_context<P>&, std::vector<double>&);
///         void save_state(aancf::state_writer& out) const { out.write_double(last_t_); }
///         void load_state(aancf::state_reader& in) { last_t_ = in.read_double("my_estimator last_t"); }
///         double last_t_ = 0;
///     };
#include <string>
#include <type_traits>
#include <utility>

#include "aancf/io/state_stream.hpp"

namespace aancf {

namespace detail {
template <class P, class = void>
struct has_save_state : std::false_type {};
template <class P>
struct has_save_state<P, std::void_t<decltype(std::declval<const P&>().save_state(std::declval<state_writer&>()))>>
    : std::true_type {};
template <class P, class = void>
struct has_load_state : std::false_type {};
template <class P>
struct has_load_state<P, std::void_t<decltype(std::declval<P&>().load_state(std::declval<state_reader&>()))>>
    : std::true_type {};
template <class P, class = void>
struct mentions_save_state : std::false_type {};
template <class P>
struct mentions_save_state<P, std::void_t<decltype(&P::save_state)>> : std::true_type {};
template <class P, class = void>
struct mentions_load_state : std::false_type {};
template <class P>
struct mentions_load_state<P, std::void_t<decltype(&P::load_state)>> : std::true_type {};
}  // namespace detail

/// True if P keeps state between checks and can save and load it (see the file comment).
template <class P>
inline constexpr bool has_policy_state_v = detail::has_save_state<P>::value&& detail::has_load_state<P>::value;

/// Compile-time check of the optional requirement, with a readable message; called wherever a policy's
/// state is saved or loaded.
template <class P>
constexpr void check_policy_state() {
    constexpr bool save = detail::has_save_state<P>::value || detail::mentions_save_state<P>::value;
    constexpr bool load = detail::has_load_state<P>::value || detail::mentions_load_state<P>::value;
    static_assert(save == load && save == has_policy_state_v<P>,
                  "aancf: this policy has only one of save_state / load_state, or one with another signature: a "
                  "stateful policy needs both `void save_state(aancf::state_writer&) const` and "
                  "`void load_state(aancf::state_reader&)` (see aancf/adaptivity/policy_state.hpp)");
}

/// Saves P's state if it has one (nothing otherwise).
template <class P>
void save_policy_state(const P& policy, state_writer& out) {
    static_assert((check_policy_state<P>(), true));
    if constexpr (has_policy_state_v<P>) policy.save_state(out);
}

/// Loads P's state if it has one (nothing otherwise).
template <class P>
void load_policy_state(P& policy, state_reader& in) {
    static_assert((check_policy_state<P>(), true));
    if constexpr (has_policy_state_v<P>) policy.load_state(in);
}

/// The state of a component that has one, as a stream of its own (a checkpoint holds some parts so,
/// framed as a string).
template <class C>
std::string state_bytes(const C& component) {
    static_assert(has_policy_state_v<C>, "aancf: state_bytes needs save_state(state_writer&) and load_state");
    state_writer out;
    component.save_state(out);
    return out.bytes();
}

/// Loads what state_bytes() gave; `what` names the stream in messages. Throws state_stream_error if the bytes
/// are truncated or some are left over.
template <class C>
void load_state_bytes(C& component, const std::string& bytes, std::string what) {
    static_assert(has_policy_state_v<C>, "aancf: load_state_bytes needs save_state and load_state(state_reader&)");
    state_reader in(bytes, std::move(what));
    component.load_state(in);
    in.expect_end();
}

}  // namespace aancf

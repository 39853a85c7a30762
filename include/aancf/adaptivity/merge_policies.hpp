#pragma once
/// @file merge_policies.hpp
/// Merge policies: the last word on whether a pair that the bending-angle rule would merge is merged,
/// judged on the jumps the merge would cause (THEORY.md section 4; the paper, sections 7.3.2 and 8.1.2).
///
/// A merge policy is any type with `bool allows(const merge_jumps<Scalar>& jumps) const`; the
/// refinement policy calls it with predict_merge_jumps() of the pair (refinement_policy.hpp).
///
///     aancf::bending_angle_refinement<double> refinement;
///     auto marks = refinement.mark(cable, q, aancf::plain_merge{});                        // the paper's AANCF
///     auto gentle = refinement.mark(cable, q, aancf::continuity_merge<double>(1e-4, 1e-2)); // sect. 8.1.2
#include <cmath>

#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

/// The paper's AANCF merge (sect. 7.2.2): the bending-angle conditions alone decide; any jump is accepted.
struct plain_merge {
    template <class Scalar>
    bool allows(const merge_jumps<Scalar>& /*jumps*/) const {
        return true;
    }
};

/// The continuity-optimised merge (paper sect. 8.1.2; THEORY.md section 4): a pair is merged only if the
/// deleted node's jumps are bounded, |dq_d0| <= delta0 [m] and |dq_d1| <= delta1 [-] (Euclidean norms).
/// The paper prints no values for the bounds.
template <class Scalar = double>
class continuity_merge {
public:
    /// Throws std::invalid_argument unless delta0 and delta1 are positive and finite.
    ///
    /// Defaults, chosen by measurement on the paper's benchmark (falling_cable, 3 s, clamped; sweep over
    /// delta0 in {1e-5, 1e-4, 1e-3} m and delta1 in {1e-3, 1e-2, 1e-1}): with delta0 = 1e-4 m and
    /// delta1 = 1e-2 the largest energy change at a merge is 0.016 J (plain merge: 1.27 J), no merge
    /// happens before 2.1 s (the paper: the merges at 0.54 and 1.03 s disappear), and the tip error to a
    /// 72-element run falls from 0.20 m (plain) to 0.11 m. The scale behind delta0: a position jump
    /// stretches the merged element and stores EA dq_d0^2 / (2L), 1e-3 J for the paper's cable at 1e-4 m;
    /// delta0 = 1e-5 m allows almost no merges (13 elements at 3 s), 1e-3 m lets 0.09 J jumps through.
    explicit continuity_merge(Scalar delta0 = Scalar(1e-4), Scalar delta1 = Scalar(1e-2))
        : delta0_(delta0), delta1_(delta1) {
        require_positive(delta0, "continuity_merge", "delta0", "m");
        require_positive(delta1, "continuity_merge", "delta1");
    }

    Scalar delta0() const { return delta0_; }  ///< bound on |dq_d0| [m]
    Scalar delta1() const { return delta1_; }  ///< bound on |dq_d1| [-]

    bool allows(const merge_jumps<Scalar>& jumps) const {
        return jumps.position_norm() <= delta0_ && jumps.slope_norm() <= delta1_;
    }

private:
    Scalar delta0_;
    Scalar delta1_;
};

}  // namespace aancf

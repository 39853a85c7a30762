#pragma once
/// @file catenary.hpp
/// The closed-form elastic catenary of a mooring line (THEORY.md section 10.5): a line of unstretched length L,
/// axial stiffness EA (T = EA eps), no bending stiffness and submerged weight w per unit unstretched length, from
/// an anchor on a flat seabed (s = 0) to a fairlead at horizontal span X and height h above the anchor (s = L).
/// Where the fairlead's vertical tension V_F is below w L the line lies on the bed over L_B = L - V_F/w (the
/// touchdown point s_TD = L_B) and hangs as a catenary of horizontal tension H beyond it; otherwise it is
/// suspended all along, leaving the anchor upwards. A seabed friction coefficient C_B lets the tension fall
/// along the laid part towards the anchor, T = max(H - C_B w (L_B - s), 0) (the line dragged towards the
/// fairlead: friction fully mobilised). Without a seabed (catenary_line::on_seabed = false) the line hangs
/// freely between the two points, also below the anchor. This is the form mooring codes start from (Jonkman's
/// quasi-static line of FAST, MAP, MoorDyn); H and V_F are found by Newton's method on its two closed-form
/// equations for the span and the height.
///
///     aancf::catenary_line<double> line{850.0, 7.536e8, 1065.6};           // L [m], EA [N], w [N/m]
///     aancf::catenary_plane<double, 2> plane({0, -200}, {800, -20}, {0, -9.81});
///     aancf::elastic_catenary<double> shape(line, plane.span(), plane.height());
///     double T_F = shape.fairlead_tension(), s_TD = shape.touchdown();
///     Eigen::VectorXd q = aancf::catenary_nodal_coordinates(shape, plane, cable.mesh());  // ANCF nodes on it
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "aancf/mesh/line_mesh.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// The line a catenary is made of, and how far its ends may be apart.
template <class Scalar = double>
struct catenary_line {
    Scalar length = 0;             ///< L [m], unstretched, > 0
    Scalar axial_stiffness = 0;    ///< EA [N] > 0
    Scalar weight_per_length = 0;  ///< w [N/m] > 0, the submerged weight per unit unstretched length
    Scalar seabed_friction = 0;    ///< C_B >= 0 (0: frictionless bed)
    bool on_seabed = true;         ///< the anchor lies on a seabed the line rests on (false: no bed)
    /// The fairlead may be at most L (1 + allowed_stretch) from the anchor (>= 0; 0: never farther than the line is
    /// long, a catenary start; a taut line needs more).
    Scalar allowed_stretch = 0;

    void validate() const {
        require_positive(length, "catenary_line", "length", "m");
        require_positive(axial_stiffness, "catenary_line", "axial_stiffness", "N");
        require_positive(weight_per_length, "catenary_line", "weight_per_length (submerged)", "N/m");
        require_non_negative(seabed_friction, "catenary_line", "seabed_friction");
        require_non_negative(allowed_stretch, "catenary_line", "allowed_stretch");
    }
};

/// The elastic catenary between an anchor (s = 0, on the bed) and a fairlead at span X and height h
/// (THEORY.md section 10.5), solved on construction.
template <class Scalar = double>
class elastic_catenary {
public:
    /// A point of the line: position (x along the span, z up, from the anchor) [m], tension T [N], and the unit
    /// tangent (cos, sin) towards the fairlead.
    struct point {
        Scalar x = 0, z = 0, tension = 0, cos = 1, sin = 0;
    };

    /// Solves for H and V_F. Throws std::invalid_argument naming the parameter and its value for a line that is
    /// invalid (catenary_line::validate), a span that is not positive, a height below the bed (on_seabed), the
    /// fairlead farther than L (1 + allowed_stretch), or a line so long that it would double back on the bed.
    elastic_catenary(const catenary_line<Scalar>& line, Scalar span, Scalar height)
        : line_(line), span_(span), height_(height) {
        line.validate();
        require_positive(span, "elastic_catenary", "span (horizontal distance from anchor to fairlead)", "m");
        require_parameter(is_finite(height), "elastic_catenary", "height", "finite", height, "m");
        if (line.on_seabed)
            require_parameter(height >= 0, "elastic_catenary", "height (of the fairlead above the anchor on the bed)",
                              "non-negative", height, "m");
        using std::sqrt;
        const Scalar L = line.length, EA = line.axial_stiffness, w = line.weight_per_length;
        const Scalar distance = sqrt(span * span + height * height), reach = L * (1 + line.allowed_stretch);
        if (!(distance <= reach)) {
            std::ostringstream message;
            message.precision(17);
            message
                << "elastic_catenary: distance from anchor to fairlead must be at most the line's length times (1 + "
                   "allowed_stretch), "
                << reach << " m, got " << distance << " m (span " << span << " m, height " << height << " m)";
            throw std::invalid_argument(message.str());
        }
        if (line.on_seabed) {
            // the longest line that still reaches without doubling back: stretched along the bed over the span and
            // hanging vertically to the fairlead at vanishing H (the vertical part's length l with l + w l^2/(2 EA) =
            // h); a longer one would have to lie folded on the bed
            const Scalar c = EA / w, longest = span - c + sqrt(c * c + 2 * height * c);
            if (!(L < longest)) {
                std::ostringstream message;
                message.precision(17);
                message << "elastic_catenary: length must be less than " << longest
                        << " m (the span plus the length that hangs vertically over the height: a longer line "
                           "would double back on the seabed), got "
                        << L << " m";
                throw std::invalid_argument(message.str());
            }
        }
        if (line.on_seabed && height == 0)
            solve_on_the_bed();
        else
            solve();
    }

    const catenary_line<Scalar>& line() const { return line_; }
    Scalar span() const { return span_; }
    Scalar height() const { return height_; }
    /// H [N], the horizontal tension of the suspended part (and at the touchdown point).
    Scalar horizontal_tension() const { return H_; }
    /// V_F [N], the vertical tension at the fairlead.
    Scalar fairlead_vertical_tension() const { return V_F_; }
    /// T_F = sqrt(H^2 + V_F^2) [N].
    Scalar fairlead_tension() const { return std::hypot(H_, V_F_); }
    /// The anchor's horizontal and vertical tension [N]: max(H - C_B w L_B, 0) and 0 on the bed, H and V_F - w L
    /// when suspended.
    Scalar anchor_horizontal_tension() const {
        return touching_ ? std::max(Scalar(0), H_ - friction_slope() * laid_length_) : H_;
    }
    Scalar anchor_vertical_tension() const {
        return touching_ ? Scalar(0) : V_F_ - line_.weight_per_length * line_.length;
    }
    Scalar anchor_tension() const { return std::hypot(anchor_horizontal_tension(), anchor_vertical_tension()); }
    /// L_B = L - V_F/w [m], the length lying on the bed (0 when suspended).
    Scalar laid_length() const { return laid_length_; }
    /// s_TD = L_B [m], the touchdown point (0 when suspended).
    Scalar touchdown() const { return laid_length_; }
    /// True if part of the line lies on the bed (V_F <= w L on a seabed).
    bool touches_seabed() const { return touching_; }
    /// Newton iterations the solve took (0 for a line all on the bed, solved directly).
    int iterations() const { return iterations_; }

    /// The point at material coordinate s in [0, L] (clamped to it).
    point at(Scalar s) const {
        using std::asinh;
        using std::sqrt;
        const Scalar L = line_.length, EA = line_.axial_stiffness, w = line_.weight_per_length, H = H_;
        s = std::min(std::max(s, Scalar(0)), L);
        point p;
        if (touching_ && s <= laid_length_) {
            p.x = s + laid_stretch(s) / EA;
            p.tension = laid_tension(s);
            return p;
        }
        // suspended: V(s) = V_F - w (L - s) from the vertical tension V_0 at s0 (the touchdown or the anchor)
        const Scalar s0 = touching_ ? laid_length_ : Scalar(0);
        const Scalar V0 = touching_ ? Scalar(0) : V_F_ - w * L;
        const Scalar u = s - s0, V = V0 + w * u;
        const Scalar x0 = touching_ ? laid_length_ + laid_stretch(laid_length_) / EA : Scalar(0);
        const Scalar a = V / H, b = V0 / H;
        p.x = x0 + H / w * (asinh(a) - asinh(b)) + H * u / EA;
        // sqrt(1 + a^2) - sqrt(1 + b^2) without cancellation
        p.z = H / w * (a - b) * (a + b) / (sqrt(1 + a * a) + sqrt(1 + b * b)) + (V0 * u + w * u * u / 2) / EA;
        p.tension = std::hypot(H, V);
        p.cos = H / p.tension;
        p.sin = V / p.tension;
        return p;
    }
    Scalar x(Scalar s) const { return at(s).x; }
    Scalar z(Scalar s) const { return at(s).z; }
    Scalar tension(Scalar s) const { return at(s).tension; }
    /// The slope (dx/ds, dz/ds) = (1 + T/EA) (cos, sin): the stretched tangent, an ANCF node's r_x.
    Eigen::Matrix<Scalar, 2, 1> slope(Scalar s) const {
        const point p = at(s);
        return (1 + p.tension / line_.axial_stiffness) * Eigen::Matrix<Scalar, 2, 1>(p.cos, p.sin);
    }

private:
    /// C_B w [N/m], the rate at which friction takes tension off the laid part.
    Scalar friction_slope() const { return line_.seabed_friction * line_.weight_per_length; }
    /// T on the laid part, max(H - C_B w (L_B - s), 0).
    Scalar laid_tension(Scalar s) const { return std::max(Scalar(0), H_ - friction_slope() * (laid_length_ - s)); }
    /// Int_0^s T ds' on the laid part [N m] (s <= L_B), for the tension of laid_tension with L_B = laid_length_.
    Scalar laid_stretch(Scalar s) const { return laid_stretch(s, H_, laid_length_); }
    Scalar laid_stretch(Scalar s, Scalar H, Scalar LB) const {
        const Scalar cw = friction_slope();
        if (cw == 0) return H * s;
        // T = cw (s - s_0)_+ with s_0 = L_B - H/cw the point where it would reach zero
        const Scalar s0 = LB - H / cw, from = std::max(s0, Scalar(0));
        if (!(s > from)) return 0;
        return cw / 2 * ((s - s0) * (s - s0) - (from - s0) * (from - s0));
    }

    /// The span and height of the line's far end for (H, V_F), and their derivatives in H and V_F.
    struct ends {
        Scalar x, z, x_H, x_V, z_H, z_V;
    };
    ends evaluate(Scalar H, Scalar V) const {
        using std::asinh;
        using std::sqrt;
        const Scalar L = line_.length, EA = line_.axial_stiffness, w = line_.weight_per_length;
        ends e{};
        const Scalar a = V / H, ra = sqrt(1 + a * a);
        if (line_.on_seabed && V <= w * L) {
            // touching: laid over L_B, a catenary from V = 0 at the touchdown to V_F
            const Scalar LB = L - V / w, cw = friction_slope();
            Scalar stretch = H * LB, stretch_H = LB, stretch_LB = H;  // Int T over the laid part and its derivatives
            if (cw > 0) {
                const Scalar s0 = LB - H / cw;
                stretch = laid_stretch(LB, H, LB);
                stretch_H = LB - std::max(s0, Scalar(0));
                stretch_LB = std::max(Scalar(0), H - cw * LB);
            }
            e.x = LB + stretch / EA + H / w * asinh(a) + H * (L - LB) / EA;
            e.z = H / w * a * a / (ra + 1) + V * V / (2 * w * EA);
            e.x_H = stretch_H / EA + (asinh(a) - a / ra) / w + (L - LB) / EA;
            e.x_V = -1 / w - stretch_LB / (w * EA) + 1 / (w * ra) + H / (w * EA);
            e.z_H = (ra - 1 - a * a / ra) / w;
            e.z_V = a / (w * ra) + V / (w * EA);
            return e;
        }
        const Scalar V0 = V - w * L, b = V0 / H, rb = sqrt(1 + b * b);
        e.x = H / w * (asinh(a) - asinh(b)) + H * L / EA;
        e.z = H / w * (a - b) * (a + b) / (ra + rb) + (V - w * L / 2) * L / EA;
        e.x_H = (asinh(a) - a / ra - asinh(b) + b / rb) / w + L / EA;
        e.x_V = (1 / ra - 1 / rb) / w;
        e.z_H = (1 / ra - 1 / rb) / w;
        e.z_V = (a / ra - b / rb) / w + L / EA;
        return e;
    }

    /// Newton's method on x(H, V_F) = X, z(H, V_F) = h with a backtracking line search, H kept positive (and V_F
    /// too on a bed, where the height is even in V_F on the touching branch), from the start of Peyrot and Goulois
    /// that FAST's and MoorDyn's catenary routines use.
    void solve() {
        using std::abs;
        using std::sqrt;
        const Scalar L = line_.length, w = line_.weight_per_length, X = span_, h = height_;
        const Scalar lambda = sqrt(X * X + h * h) >= L ? Scalar(0.2) : sqrt(3 * ((L * L - h * h) / (X * X) - 1));
        Scalar H = std::max(abs(w * X / (2 * lambda)), Scalar(1e-6) * w * L);
        Scalar V = w / 2 * (h / std::tanh(lambda) + L);
        if (line_.on_seabed) V = std::max(V, Scalar(1e-6) * w * L);
        const auto misfit = [&](const ends& e) { return std::max(abs(e.x - X), abs(e.z - h)); };
        // converged when the ends miss by the round-off of x and z (sums of terms up to L + X: a few eps (L + X)),
        // or when a step no longer lowers the misfit (round-off reached; checked against 1e-9 (L + X) below)
        const Scalar tolerance = 4 * std::numeric_limits<Scalar>::epsilon() * (L + X);
        ends e = evaluate(H, V);
        for (iterations_ = 0; iterations_ < max_iterations; ++iterations_) {
            const Scalar current = misfit(e);
            if (current <= tolerance) break;
            const Scalar det = e.x_H * e.z_V - e.x_V * e.z_H;
            Scalar dH = -(e.z_V * (e.x - X) - e.x_V * (e.z - h)) / det;
            Scalar dV = -(-e.z_H * (e.x - X) + e.x_H * (e.z - h)) / det;
            if (!is_finite(dH) || !is_finite(dV)) break;
            // at most 90 % of the way to zero in H (and in V_F on a bed) in one step
            Scalar step = 1;
            if (H + dH < H / 10) step = std::min(step, Scalar(0.9) * H / -dH);
            if (line_.on_seabed && V + dV < V / 10) step = std::min(step, Scalar(0.9) * V / -dV);
            ends trial = evaluate(H + step * dH, V + step * dV);
            for (int halving = 0; halving < 40 && !(misfit(trial) < current); ++halving) {
                step /= 2;
                trial = evaluate(H + step * dH, V + step * dV);
            }
            if (!(misfit(trial) < current)) break;  // no descent: round-off reached, or a failure (checked below)
            H += step * dH;
            V += step * dV;
            e = trial;
        }
        if (!(misfit(e) <= Scalar(1e-9) * (L + X))) {
            std::ostringstream message;
            message.precision(17);
            message << "elastic_catenary: Newton's method did not converge for span " << X << " m, height " << h
                    << " m, length " << L << " m (misfit " << misfit(e) << " m after " << iterations_ << " iterations)";
            throw std::runtime_error(message.str());
        }
        H_ = H;
        V_F_ = V;
        touching_ = line_.on_seabed && V <= w * L;
        laid_length_ = touching_ ? L - V / w : Scalar(0);
    }

    /// h = 0 on a bed: V_F = 0 and the whole line laid, X = L + Int_0^L T ds / EA solved for H directly.
    void solve_on_the_bed() {
        using std::sqrt;
        const Scalar L = line_.length, EA = line_.axial_stiffness, cw = friction_slope();
        const Scalar stretch = EA * (span_ - L);  // Int_0^L T ds; positive (span > L, checked as L < longest)
        if (cw == 0 || stretch >= cw * L * L / 2)
            H_ = (stretch + cw * L * L / 2) / L;  // T > 0 all along: Int = H L - cw L^2 / 2
        else
            H_ = sqrt(2 * cw * stretch);  // zero near the anchor: Int = H^2 / (2 cw)
        V_F_ = 0;
        touching_ = true;
        laid_length_ = L;
        iterations_ = 0;
    }

    static constexpr int max_iterations = 200;
    catenary_line<Scalar> line_;
    Scalar span_, height_;
    Scalar H_ = 0, V_F_ = 0, laid_length_ = 0;
    bool touching_ = false;
    int iterations_ = 0;
};

/// The vertical plane through an anchor and a fairlead, in which a catenary hangs: the horizontal unit vector
/// e_h from the anchor towards the fairlead, up = -g/|g|, the span X = |P (f - a)| (P the projection on the
/// horizontal) and the height h = up . (f - a). Planar (Dim = 2) or spatial (Dim = 3).
template <class Scalar = double, int Dim = 2>
class catenary_plane {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;

    /// Throws std::invalid_argument for a gravity that is zero or not finite, or a fairlead straight above or
    /// below the anchor (no vertical plane through both).
    catenary_plane(const space_vector& anchor, const space_vector& fairlead, const space_vector& gravity)
        : anchor_(anchor) {
        require_parameter(is_finite(gravity.norm()) && gravity.norm() > 0, "catenary_plane", "gravity",
                          "non-zero and finite (it defines up)", gravity.norm(), "m/s^2");
        require_parameter(is_finite(anchor.norm()) && is_finite(fairlead.norm()), "catenary_plane",
                          "anchor and fairlead", "finite", (fairlead - anchor).norm(), "m");
        up_ = -gravity / gravity.norm();
        const space_vector d = fairlead - anchor;
        height_ = up_.dot(d);
        const space_vector horizontal = d - height_ * up_;
        span_ = horizontal.norm();
        require_parameter(span_ > 1e-12 * d.norm(), "catenary_plane",
                          "span (horizontal distance from anchor to fairlead)",
                          "positive (the fairlead not straight above the anchor)", span_, "m");
        horizontal_ = horizontal / span_;
    }

    Scalar span() const { return span_; }
    Scalar height() const { return height_; }
    const space_vector& anchor() const { return anchor_; }
    const space_vector& horizontal() const { return horizontal_; }
    const space_vector& up() const { return up_; }
    /// a + x e_h + z up.
    space_vector position(Scalar x, Scalar z) const { return anchor_ + x * horizontal_ + z * up_; }
    /// x e_h + z up (a direction or slope given in the plane).
    space_vector direction(Scalar x, Scalar z) const { return x * horizontal_ + z * up_; }

private:
    space_vector anchor_, horizontal_, up_;
    Scalar span_ = 0, height_ = 0;
};

/// The ANCF nodal coordinates of `mesh` on the catenary `shape` placed in `plane` (THEORY.md section 10.5): at
/// each node, in the mesh's order and cable_problem's layout [r_j; r_x,j], the position r(s_j) and the stretched
/// tangent r_x = (1 + T/EA) t. The mesh must span [0, L] of the catenary's line (to 1e-12 L); the catenary's span
/// and height are the plane's (to 1e-9 of the distance), else std::invalid_argument. The first node lies at the
/// anchor, the last at the fairlead to round-off, the laid part on the bed's surface (a spring bed's statics sinks
/// it by w/(k d_h) from there). Where friction leaves the anchor without tension (T_A = 0), the laid part near it
/// is slack: a pure cable (EI = 0) is not statically well posed from such a start (THEORY.md section 8.1).
template <class Scalar, int Dim>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> catenary_nodal_coordinates(const elastic_catenary<Scalar>& shape,
                                                                    const catenary_plane<Scalar, Dim>& plane,
                                                                    const line_mesh<Scalar>& mesh) {
    using std::abs;
    const Scalar L = shape.line().length;
    require_parameter(abs(mesh.node_at(0).s) <= Scalar(1e-12) * L && abs(mesh.length() - L) <= Scalar(1e-12) * L,
                      "catenary_nodal_coordinates", "mesh length (the catenary line's length)", "equal to it",
                      mesh.length(), "m");
    const Scalar distance = std::hypot(plane.span(), plane.height());
    require_parameter(abs(shape.span() - plane.span()) <= Scalar(1e-9) * distance &&
                          abs(shape.height() - plane.height()) <= Scalar(1e-9) * distance,
                      "catenary_nodal_coordinates", "catenary's span (the plane's)", "equal to it", shape.span(), "m");
    constexpr int node_dofs = 2 * Dim;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> q(static_cast<Eigen::Index>(node_dofs * mesh.node_count()));
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        const Scalar s = mesh.node_at(j).s;
        const typename elastic_catenary<Scalar>::point p = shape.at(s);
        const Scalar stretch = 1 + p.tension / shape.line().axial_stiffness;
        const Eigen::Index at = static_cast<Eigen::Index>(node_dofs * j);
        q.template segment<Dim>(at) = plane.position(p.x, p.z);
        q.template segment<Dim>(at + Dim) = plane.direction(stretch * p.cos, stretch * p.sin);
    }
    return q;
}

}  // namespace aancf

// Tests of the closed-form elastic catenary (include/aancf/model/catenary.hpp, THEORY.md section 10.5) and of the
// mooring line's statics against it: the closed form satisfies the equilibrium of a line on a bed (finite
// differences of its positions against its tension), meets its ends and is continuous at the touchdown point; its
// nodal coordinates put a planar or spatial cable on it; and the finite element cable in water on the seabed
// (buoyancy, the bed's contact, THEORY.md sections 10.2 and 10.4), solved by aancf::static_solver from that
// start, has the closed form's fairlead tension, touchdown point and, with friction, anchor tension; from a straight
// start (the line laid on the bed, the fairlead then brought up) it reaches the same equilibrium, also in a current.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/analysis/static_solver.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/loads/buoyancy.hpp"
#include "aancf/loads/morison_drag.hpp"
#include "aancf/loads/seabed_contact.hpp"
#include "aancf/loads/water.hpp"
#include "aancf/model/catenary.hpp"

// (a namespace of its own: test_loads compiles its files as one unit, CMake UNITY_BUILD)
namespace mooring_statics_test {

namespace {
using vec2 = Eigen::Vector2d;
using vec3 = Eigen::Vector3d;
using catenary = aancf::elastic_catenary<double>;

// The mooring line of the shipped scenario mooring_line.toml: an 850 m chain-like line in 200 m of water.
constexpr double line_length = 850, d_h = 0.0766, rho_A = 113.35, EA = 7.536e8, rho_w = 1025, g = 9.81;
constexpr double bed_height = -200;
const vec2 anchor(0, bed_height), fairlead(800, -20), gravity(0, -g);

// w = (rho A - rho_w A_h) g = 1065.6 N/m, the weight in water per unit unstretched length
double submerged_weight() { return (rho_A - rho_w * M_PI * d_h * d_h / 4) * g; }

aancf::catenary_line<double> mooring_line(double friction = 0) {
    aancf::catenary_line<double> line;
    line.length = line_length;
    line.axial_stiffness = EA;
    line.weight_per_length = submerged_weight();
    line.seabed_friction = friction;
    return line;
}

// Checks that the closed form satisfies the equilibrium of a line of no bending stiffness, by finite differences
// of its positions (nothing of the closed form's own tangent is used): on the suspended part the stretch |r'| =
// 1 + T/EA and the force N = T r'/|r'| with N_x = H constant and dN_z/ds = w (the weight); on the laid part z = 0,
// the stretch, and dT/ds = C_B w where T > 0 (the friction), 0 where the tension is zero; the ends at (0, 0) and
// (X, h) with the end tensions; and continuity at the touchdown point.
void check_closed_form(const catenary& c, const std::string& what) {
    const aancf::catenary_line<double>& line = c.line();
    const double L = line.length, w = line.weight_per_length, H = c.horizontal_tension(), EA_ = line.axial_stiffness;
    const double cw = line.seabed_friction * w, LB = c.laid_length(), TF = c.fairlead_tension();
    const auto r = [&](double s) { return vec2(c.x(s), c.z(s)); };
    // central differences: the positions' step 1 cm (truncation ~ (kappa h)^2/6 ~ 1e-10 of the slope for kappa ~
    // w/H ~ 2e-3 1/m; round-off ~ 1e-16 |x| / h ~ 1e-11) and, for dN/ds, 0.5 m (N_z is linear in s on the suspended
    // part and T on the laid one, so that only round-off remains, ~ T 1e-11 / 0.5 m ~ 1e-5 N/m)
    const double h1 = 1e-2, h2 = 0.5;
    const auto force = [&](double s) {
        const vec2 slope = (r(s + h1) - r(s - h1)) / (2 * h1);
        return vec2(c.tension(s) * slope / slope.norm());
    };
    double stretch_error = 0, horizontal_error = 0, weight_error = 0, friction_error = 0, laid_height = 0;
    const int samples = 400;
    for (int k = 1; k < samples; ++k) {
        const double s = L * k / samples;
        if (s - h2 - h1 < 0 || s + h2 + h1 > L) continue;
        if (c.touches_seabed() && std::abs(s - LB) < h2 + 2 * h1) continue;  // the touchdown's kink
        const vec2 slope = (r(s + h1) - r(s - h1)) / (2 * h1);
        stretch_error = std::max(stretch_error, std::abs(slope.norm() - (1 + c.tension(s) / EA_)));
        if (c.touches_seabed() && s < LB) {
            laid_height = std::max(laid_height, std::abs(c.z(s)));
            const double s0 = LB - H / std::max(cw, 1e-300);  // where the laid tension would reach zero
            if (cw > 0 && std::abs(s - s0) < h2 + 2 * h1) continue;
            const double expected = cw > 0 && s < s0 ? 0 : cw;
            friction_error =
                std::max(friction_error, std::abs((force(s + h2)(0) - force(s - h2)(0)) / (2 * h2) - expected));
        } else {
            horizontal_error = std::max(horizontal_error, std::abs(force(s)(0) - H));
            weight_error = std::max(weight_error, std::abs((force(s + h2)(1) - force(s - h2)(1)) / (2 * h2) - w));
        }
    }
    const vec2 end = r(L);
    const double end_error = std::max(std::abs(end(0) - c.span()), std::abs(end(1) - c.height()));
    INFO(what << ": H = " << H << " N, V_F = " << c.fairlead_vertical_tension() << " N, L_B = " << LB
              << " m, T_A = " << c.anchor_tension() << " N, " << c.iterations() << " Newton iterations\n"
              << "  max | |r'| - (1 + T/EA) | = " << stretch_error << ", max |N_x - H| = " << horizontal_error
              << " N, max |dN_z/ds - w| = " << weight_error << " N/m, max |dT/ds - C_B w| (laid) = " << friction_error
              << " N/m, max |z| (laid) = " << laid_height << " m, end misfit " << end_error << " m");
    CHECK(r(0).norm() == 0.0);
    CHECK(end_error <= 1e-9);  // Newton to round-off: ~1e-13 m measured, 1e-9 m the bound on its misfit
    CHECK(stretch_error <= 1e-9);
    CHECK(horizontal_error <= 1e-8 * TF);
    CHECK(weight_error <= 1e-6 * w);
    CHECK(friction_error <= 1e-6 * w);
    CHECK(laid_height == 0.0);
    // the end tensions: T(L) = sqrt(H^2 + V_F^2), T(0) the anchor's
    CHECK(std::abs(c.tension(L) - TF) <= 1e-12 * TF);
    CHECK(std::abs(c.tension(0) - c.anchor_tension()) <= 1e-9 * TF);
    if (c.touches_seabed() && LB > 0) {
        // continuity at the touchdown point: across 2 eps the position moves by ~2 eps, the tension by (1 + C_B)
        // w eps, the direction by w eps / H (and no jump); the tangent is horizontal there
        const double eps = 1e-6;
        const auto below = c.at(LB - eps), above = c.at(LB + eps);
        CHECK(std::abs(above.x - below.x) <= 3 * eps);
        CHECK(std::abs(above.z - below.z) <= eps * eps);
        CHECK(std::abs(above.tension - below.tension) <= 2 * (1 + line.seabed_friction) * w * eps);
        CHECK(std::abs(above.sin - below.sin) <= 2 * w * eps / H);
        CHECK(std::abs(c.at(LB).sin) <= 1e-12);
        CHECK(std::abs(c.tension(LB) - H) <= 1e-9 * H);
    }
}
}  // namespace

TEST_CASE("The elastic catenary satisfies a line's equilibrium, meets its ends and is continuous at touchdown",
          "[loads][catenary]") {
    const double w = submerged_weight();
    const catenary mooring(mooring_line(), 800, 180);
    REQUIRE(mooring.touches_seabed());
    check_closed_form(mooring, "mooring line, frictionless");
    // T_F = H + w h on a frictionless bed, exactly for an inextensible line; the stretch changes it by
    // -w Int sin^2 T/EA ds, O(w h T_F/EA) = 1.7e-4 relative: the form is the elastic one
    const double inextensible = mooring.horizontal_tension() + w * 180;
    CHECK(std::abs(mooring.fairlead_tension() - inextensible) / inextensible <= 5e-4);
    CHECK(std::abs(mooring.fairlead_tension() - inextensible) / inextensible >= 1e-5);

    // friction: the anchor keeps max(H - C_B w L_B, 0) (C_B = 0.5: 0.55 H; C_B = 3: zero over the first 254 m)
    const catenary rubbing(mooring_line(0.5), 800, 180);
    check_closed_form(rubbing, "mooring line, C_B = 0.5");
    CHECK(rubbing.anchor_tension() ==
          Approx(rubbing.horizontal_tension() - 0.5 * w * rubbing.laid_length()).epsilon(1e-14));
    const catenary holding(mooring_line(3.0), 800, 180);
    check_closed_form(holding, "mooring line, C_B = 3");
    CHECK(holding.anchor_tension() == 0.0);
    CHECK(holding.tension(100.0) == 0.0);

    // fully suspended: the fairlead high above, the line leaves the anchor upwards (V_A = V_F - w L > 0)
    const catenary hanging(mooring_line(), 400, 700);
    REQUIRE_FALSE(hanging.touches_seabed());
    CHECK(hanging.anchor_vertical_tension() > 0);
    check_closed_form(hanging, "fully suspended");
    // without a bed the line sags below its lower end (V_A < 0)
    aancf::catenary_line<double> free_line = mooring_line();
    free_line.on_seabed = false;
    const catenary sagging(free_line, 600, -100);
    CHECK(sagging.anchor_vertical_tension() < 0);
    check_closed_form(sagging, "no bed, fairlead 100 m below the anchor");
    // all on the bed, pulled 1 m beyond its length: T = EA (X/L - 1) without friction
    aancf::catenary_line<double> taut = mooring_line();
    taut.allowed_stretch = 0.01;
    const catenary laid(taut, line_length + 1, 0);
    CHECK(laid.laid_length() == line_length);
    CHECK(laid.horizontal_tension() == Approx(EA / line_length).epsilon(1e-12));
    check_closed_form(laid, "all on the bed");
}

TEST_CASE("The catenary's Newton iteration converges from its start over a range of configurations",
          "[loads][catenary]") {
    // spans 5 ... 1000 m, heights 0 ... 840 m (and -840 m without a bed), a stiff and a soft line, with and
    // without friction: every reachable configuration meets its ends to 1e-9 m (1.4e-12 m measured), in at most 15
    // iterations (8 measured here, 12 on a grid of 15 m)
    int solved = 0, most = 0;
    double worst = 0;
    for (double X = 5; X <= 1000; X += 35)
        for (double h = -840; h <= 840; h += 35)
            for (bool bed : {true, false})
                for (double friction : {0.0, 1.0})
                    for (double stiffness : {EA, 1e6}) {
                        aancf::catenary_line<double> line = mooring_line(friction);
                        line.on_seabed = bed;
                        line.axial_stiffness = stiffness;
                        line.allowed_stretch = 0.01;
                        if ((bed && h < 0) || std::hypot(X, h) > 1.01 * line_length) continue;
                        const double longest = X - stiffness / line.weight_per_length +
                                               std::sqrt(std::pow(stiffness / line.weight_per_length, 2) +
                                                         2 * h * stiffness / line.weight_per_length);
                        if (bed && line_length >= longest) continue;
                        const catenary c(line, X, h);
                        ++solved;
                        most = std::max(most, c.iterations());
                        worst = std::max({worst, std::abs(c.x(line_length) - X), std::abs(c.z(line_length) - h)});
                    }
    INFO(solved << " configurations: at most " << most << " iterations, largest end misfit " << worst << " m");
    CHECK(solved > 1000);
    CHECK(worst <= 1e-9);
    CHECK(most <= 15);
}

TEST_CASE("An unreachable or invalid catenary is refused naming the parameter and its value",
          "[loads][catenary][input]") {
    const auto message = [](const aancf::catenary_line<double>& line, double X, double h) {
        try {
            catenary c(line, X, h);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    using Catch::Matchers::Contains;
    // the fairlead 917.8 m from the anchor, beyond the 850 m line
    CHECK_THAT(message(mooring_line(), 900, 180), Contains("distance from anchor to fairlead") && Contains("917.8"));
    // a line too long for the span: it would double back on the bed
    CHECK_THAT(message(mooring_line(), 300, 180), Contains("length must be less than") && Contains("850"));
    CHECK_THAT(message(mooring_line(), 800, -5), Contains("height") && Contains("-5"));
    CHECK_THAT(message(mooring_line(), 0, 180), Contains("span"));
    aancf::catenary_line<double> bad = mooring_line();
    bad.weight_per_length = -1;
    CHECK_THAT(message(bad, 800, 180), Contains("weight_per_length") && Contains("-1"));
    bad = mooring_line(-0.2);
    CHECK_THAT(message(bad, 800, 180), Contains("seabed_friction") && Contains("-0.2"));
    bad = mooring_line();
    bad.axial_stiffness = 0;
    CHECK_THAT(message(bad, 800, 180), Contains("axial_stiffness"));
    CHECK_THROWS_WITH((aancf::catenary_plane<double, 2>(anchor, vec2(0, 0), gravity)), Contains("span"));
}

TEST_CASE("The catenary's nodal coordinates put a planar or spatial cable on it", "[loads][catenary]") {
    // The nodes of a 17-element mesh: positions on the closed form, slopes its stretched tangent; in space the
    // same line in the vertical plane through an anchor and a fairlead 30 degrees off the x axis, with the same
    // coordinates (x, z) in that plane to round-off (1e-12 m, |r| ~ 1e3 m).
    const aancf::line_mesh<double> mesh(line_length, 17);
    const aancf::catenary_plane<double, 2> plane(anchor, fairlead, gravity);
    const catenary shape(mooring_line(), plane.span(), plane.height());
    const Eigen::VectorXd q = aancf::catenary_nodal_coordinates(shape, plane, mesh);
    const double angle = M_PI / 6;
    const vec3 anchor3(5, -7, bed_height), along(std::cos(angle), std::sin(angle), 0);
    const aancf::catenary_plane<double, 3> plane3(anchor3, anchor3 + 800 * along + vec3(0, 0, 180), vec3(0, 0, -g));
    const catenary shape3(mooring_line(), plane3.span(), plane3.height());
    const Eigen::VectorXd q3 = aancf::catenary_nodal_coordinates(shape3, plane3, mesh);
    REQUIRE(q.size() == 4 * 18);
    REQUIRE(q3.size() == 6 * 18);
    double planar = 0, spatial = 0, off_plane = 0;
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        const double s = mesh.node_at(j).s;
        const vec2 r(shape.x(s), shape.z(s)), slope = shape.slope(s);
        planar =
            std::max({planar, (q.segment<2>(4 * j) - (anchor + r)).norm(), (q.segment<2>(4 * j + 2) - slope).norm()});
        const vec3 d = q3.segment<3>(6 * j) - anchor3, e = q3.segment<3>(6 * j + 3);
        spatial = std::max({spatial, std::abs(d.dot(along) - r(0)), std::abs(d(2) - r(1)),
                            std::abs(e.dot(along) - slope(0)), std::abs(e(2) - slope(1))});
        off_plane = std::max(
            {off_plane, std::abs(d.dot(vec3(-along(1), along(0), 0))), std::abs(e.dot(vec3(-along(1), along(0), 0)))});
    }
    INFO("planar " << planar << ", spatial " << spatial << ", out of the plane " << off_plane);
    CHECK(planar <= 1e-12);
    CHECK(spatial <= 1e-12);
    CHECK(off_plane <= 1e-12);
    // the fairlead node where the plane says, the anchor's at the anchor
    CHECK((q.segment<2>(4 * 17) - fairlead).norm() <= 1e-9);
    CHECK(q.segment<2>(0) == anchor);
    // a mesh of another length is refused
    CHECK_THROWS_AS(aancf::catenary_nodal_coordinates(shape, plane, aancf::line_mesh<double>(800.0, 4)),
                    std::invalid_argument);
}

namespace {
// The finite element mooring line: the engineering strain element, so that T = EA (|r_x| - 1) as in the closed form
// (the Green-Lagrange strain's EA (|r_x|^2 - 1)/2 |r_x| differs by 3/2 T/EA = 1.4e-3 relative at T_F); planar, or
// spatial in the vertical plane 30 degrees off the x axis through an anchor at (5, -7, -200) with gravity along -z.
template <int D>
using mooring_problem =
    aancf::cable_problem<aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::geometric_curvature, D>>;
template <int D>
struct mooring_geometry;
template <>
struct mooring_geometry<2> {
    static vec2 anchor_point() { return anchor; }
    static vec2 fairlead_point() { return fairlead; }
    static vec2 gravity_vector() { return gravity; }
};
template <>
struct mooring_geometry<3> {
    static vec3 along() { return vec3(std::cos(M_PI / 6), std::sin(M_PI / 6), 0); }
    static vec3 anchor_point() { return vec3(5, -7, bed_height); }
    static vec3 fairlead_point() { return anchor_point() + 800 * along() + vec3(0, 0, 180); }
    static vec3 gravity_vector() { return vec3(0, 0, -g); }
};

// The bed's friction on a line dragged slowly towards the fairlead: the seabed_resistance at the configuration with
// the slip velocity held at 0.1 m/s along +x, ten times the slip speed v_s, so that friction is fully mobilised
// (mu F_n against the slide, as the closed form with C_B = mu assumes) where statics (r_dot = 0) has none.
struct sliding_friction {
    aancf::seabed_resistance<double, 2> resistance;
    vec2 slip;
    aancf::cable_point<double, 2> moving(const aancf::cable_point<double, 2>& p) const {
        aancf::cable_point<double, 2> m = p;
        m.r_dot = slip;
        return m;
    }
    void force(const aancf::cable_point<double, 2>& p, aancf::line_force<double, 2>& f) const {
        resistance.force(moving(p), f);
    }
    void stiffness(const aancf::cable_point<double, 2>& p, aancf::line_tangent<double, 2>& K) const {
        resistance.stiffness(moving(p), K);
    }
    int quadrature_points() const { return resistance.quadrature_points(); }
};

// Where the contact that holds at s ends: scanned from s in 1 cm steps to where the penetration is no longer
// positive, then bisected to 1e-9 m.
template <class Penetration>
double contact_end_from(const Penetration& penetration, double s) {
    while (s < line_length && penetration(s) > 0) s += 0.01;
    double in = s - 0.01, outside = s;
    while (outside - in > 1e-9) {
        const double middle = (in + outside) / 2;
        (penetration(middle) > 0 ? in : outside) = middle;
    }
    return in;
}

// What the static equilibrium gives.
struct mooring_equilibrium {
    double fairlead_tension = 0;       ///< |R_F|, the fairlead's reaction [N]
    double anchor_tension = 0;         ///< |R_A|, the anchor's
    double contact_end = 0;            ///< the end of the contact interval that starts on the laid part [m]
    double sink = 0;                   ///< the penetration halfway along the laid part [m]
    std::vector<double> laid_tension;  ///< EA eps at 1/4, 1/2 and 3/4 of the closed form's laid length [N]
    int iterations = 0, load_steps = 0;
};

// The mooring line on `mesh`, pinned at the anchor and the fairlead, in water (gravity and buoyancy) on the bed of
// stiffness k, with the friction C_B (sliding_friction, planar) or none, solved by static_solver in one load step
// from the closed form's nodal coordinates (with the same C_B).
template <int D = 2>
mooring_equilibrium solve_mooring(const aancf::line_mesh<double>& mesh, double k, double friction = 0) {
    using space_vector = Eigen::Matrix<double, D, 1>;
    using geometry = mooring_geometry<D>;
    const space_vector down = geometry::gravity_vector();
    mooring_problem<D> cable(mesh, aancf::cable_properties<double>::resultants(EA, 0.0, rho_A));
    cable.set_gravity(down);
    const aancf::water<double, D> sea(rho_w, down);
    cable.add_line_load(aancf::buoyancy<double, D>(sea, d_h));
    // the bed's damping (MoorDyn's 3e5 Pa s/m) acts on dh/dt, zero at rest and in the horizontal slide
    const aancf::seabed<double, D> bed(down, bed_height, k, 3e5, friction, 0.0, 0.01);
    if constexpr (D == 2) {
        if (friction > 0) {
            cable.add_line_load(aancf::seabed_spring<double, 2>(bed, d_h));
            cable.add_line_load(sliding_friction{aancf::seabed_resistance<double, 2>(bed, d_h), vec2(0.1, 0)});
        }
    }
    if (friction == 0) aancf::add_seabed_contact(cable, bed, d_h);
    cable.add_constraint(aancf::pinned_node<double, D>(cable.start_node_id(), geometry::anchor_point()));
    cable.add_constraint(aancf::pinned_node<double, D>(cable.end_node_id(), geometry::fairlead_point()));
    const aancf::catenary_plane<double, D> plane(geometry::anchor_point(), geometry::fairlead_point(), down);
    const catenary start(mooring_line(friction), plane.span(), plane.height());
    aancf::static_options options;
    options.tolerance = 1e-12;
    const aancf::static_result result =
        aancf::static_solver<>(options).solve(cable, aancf::catenary_nodal_coordinates(start, plane, cable.mesh()));
    mooring_equilibrium out;
    out.iterations = result.iterations;
    out.load_steps = result.load_steps;
    // the supports' forces on the cable, R = -Phi_q^T mu, on the end nodes' positions
    Eigen::VectorXd phi;
    Eigen::SparseMatrix<double> jacobian = cable.constraint_jacobian_pattern();
    cable.constraints(0.0, result.q, phi, jacobian);
    const Eigen::VectorXd R = -(jacobian.transpose() * result.multipliers);
    out.anchor_tension = R.template segment<D>(0).norm();
    out.fairlead_tension = R.template segment<D>(R.size() - 2 * D).norm();
    // contact: scanned from halfway along the laid part in 1 cm steps to where the line leaves the bed, then
    // bisected to 1e-9 m
    const auto penetration = [&](double s) { return bed.penetration(cable.position(result.q, s)); };
    double s = start.laid_length() / 2;
    out.sink = penetration(s);
    for (double fraction : {0.25, 0.5, 0.75})
        out.laid_tension.push_back(cable.axial_force(result.q, fraction * start.laid_length()));
    out.contact_end = contact_end_from(penetration, s);
    return out;
}

// Elements of length `fine` over [centre - half_width, centre + half_width], about `coarse` elsewhere.
aancf::line_mesh<double> touchdown_mesh(double centre, double half_width, double fine, double coarse) {
    std::vector<double> s;
    const double a = centre - half_width, b = centre + half_width;
    const int before = static_cast<int>(std::ceil(a / coarse)),
              zone = static_cast<int>(std::round(2 * half_width / fine)),
              after = static_cast<int>(std::ceil((line_length - b) / coarse));
    for (int i = 0; i < before; ++i) s.push_back(a * i / before);
    for (int i = 0; i < zone; ++i) s.push_back(a + (b - a) * i / zone);
    for (int i = 0; i <= after; ++i) s.push_back(b + (line_length - b) * i / after);
    return aancf::line_mesh<double>(s);
}
}  // namespace

namespace {
// `elements` elements, uniform on [0, s_node] and on [s_node, L] (in proportion to their lengths): a node at s_node.
aancf::line_mesh<double> mesh_with_node_at(double s_node, int elements) {
    const int first = static_cast<int>(std::round(elements * s_node / line_length)), second = elements - first;
    std::vector<double> s;
    for (int i = 0; i < first; ++i) s.push_back(s_node * i / first);
    for (int i = 0; i <= second; ++i) s.push_back(s_node + (line_length - s_node) * i / second);
    return aancf::line_mesh<double>(s);
}
}  // namespace

namespace {
// As mesh_with_node_at, with the first element split into 0.02, 0.1, 0.5 and 2.5 m ones at the anchor.
aancf::line_mesh<double> anchor_graded(double s_node, int elements) {
    const aancf::line_mesh<double> base = mesh_with_node_at(s_node, elements);
    std::vector<double> s{0.0, 0.02, 0.12, 0.62, 3.12};
    for (std::size_t j = 1; j < base.node_count(); ++j) s.push_back(base.node_at(j).s);
    return aancf::line_mesh<double>(s);
}
}  // namespace

TEST_CASE("The mooring line's statics from the catenary start has the closed form's fairlead tension",
          "[loads][catenary][static]") {
    // The closed form is the rigid, frictionless bed's; the finite element bed is a spring of k d_h (THEORY.md
    // section 10.4), under which the laid line sinks delta = w/(k d_h) and whose far field is the catenary on a bed
    // delta/2 lower (see the soft bed's case below): 2.3 um on the stiff bed (k = 3e9 Pa/m), a 3e-8 change of T_F.
    const catenary rigid(mooring_line(), 800, 180);
    const double T_F = rigid.fairlead_tension();
    // 40 uniform elements: the error is the element that holds the touchdown point, whose cubic cannot follow the
    // jump of the curvature from 0 to w/H there (8.0e-5 measured on the stiff bed; 20 elements: 4.4e-4); the
    // issue's bound 1e-4
    const mooring_equilibrium stiff = solve_mooring(aancf::line_mesh<double>(line_length, 40), 3e9);
    // 40 elements with a node at the closed form's touchdown point (the catenary start says where it is): 1.3e-7
    // measured, the elements' error on the smooth parts and the bed's delta/2; bound 1e-6
    const mooring_equilibrium noded = solve_mooring(mesh_with_node_at(rigid.laid_length(), 40), 3e9);
    // the soft bed (k = 3e6 Pa/m): sinks delta/2 = 2.3 mm, which raises T_F by 3.3e-5 relative (the closed form with
    // the fairlead delta/2 higher, below); uniform 4.8e-6 (the two errors in part cancel), with a node at the
    // touchdown 3.1e-5: both within 1e-4
    const mooring_equilibrium soft = solve_mooring(aancf::line_mesh<double>(line_length, 40), 3e6);
    const mooring_equilibrium soft_noded = solve_mooring(mesh_with_node_at(rigid.laid_length(), 40), 3e6);
    INFO("closed form T_F = " << T_F << " N, H = " << rigid.horizontal_tension() << " N, L_B = " << rigid.laid_length()
                              << " m\n  stiff bed, 40 uniform: T_F " << stiff.fairlead_tension << " N (relative error "
                              << stiff.fairlead_tension / T_F - 1 << "), " << stiff.iterations << " iterations in "
                              << stiff.load_steps << " load steps\n  stiff bed, node at touchdown: relative error "
                              << noded.fairlead_tension / T_F - 1 << ", " << noded.iterations << " iterations"
                              << "\n  soft bed, 40 uniform: " << soft.fairlead_tension / T_F - 1
                              << ", node at touchdown: " << soft_noded.fairlead_tension / T_F - 1);
    CHECK(std::abs(stiff.fairlead_tension / T_F - 1) <= 1e-4);
    CHECK(std::abs(noded.fairlead_tension / T_F - 1) <= 1e-6);
    CHECK(std::abs(soft.fairlead_tension / T_F - 1) <= 1e-4);
    CHECK(std::abs(soft_noded.fairlead_tension / T_F - 1) <= 1e-4);
    // the start is close: full load in one step, a handful of Newton iterations (8-11 measured)
    for (const mooring_equilibrium* m : {&stiff, &noded, &soft, &soft_noded}) {
        CHECK(m->load_steps == 1);
        CHECK(m->iterations <= 20);
    }
    // the frictionless anchor holds H
    CHECK(std::abs(noded.anchor_tension / rigid.anchor_tension() - 1) <= 1e-4);
}

TEST_CASE("On a stiff seabed the line leaves the bed at the closed form's touchdown point",
          "[loads][catenary][static][seabed]") {
    // k = 3e9 Pa/m, 1000 x MoorDyn's: the contact ends lambda = sqrt(H/(k d_h)) = 4.6 cm beyond the rigid touchdown
    // (the string on an elastic foundation, see the soft bed's case), within the 0.1 m. With 40 elements and
    // a node at the closed form's touchdown point: 6.5 cm measured (the cubic's transition is 1.9 cm too long);
    // with 0.05 m elements over the touchdown zone, lambda to 2.5e-5 m.
    const catenary rigid(mooring_line(), 800, 180);
    const double k = 3e9, w = submerged_weight(), delta = w / (k * d_h);
    const double lambda = std::sqrt(rigid.horizontal_tension() / (k * d_h));
    const mooring_equilibrium noded = solve_mooring(mesh_with_node_at(rigid.laid_length(), 40), k);
    const mooring_equilibrium fine = solve_mooring(touchdown_mesh(rigid.laid_length(), 5, 0.05, 21.25), k);
    const catenary lowered(mooring_line(), 800, 180 + delta / 2);
    INFO("rigid touchdown s_TD = " << rigid.laid_length() << " m, lambda = " << lambda << " m; contact ends at s_TD + "
                                   << noded.contact_end - rigid.laid_length() << " m (40 elements), s_TD + "
                                   << fine.contact_end - rigid.laid_length() << " m (fine)");
    CHECK(std::abs(noded.contact_end - rigid.laid_length()) <= 0.1);
    CHECK(std::abs(fine.contact_end - rigid.laid_length()) <= 0.1);
    // 1 mm: the fine mesh's error of lambda (2.5e-5 m measured; 9e-5 m with 0.2 m elements)
    CHECK(std::abs(fine.contact_end - (lowered.laid_length() + lambda)) <= 1e-3);
}

TEST_CASE("On the soft seabed the contact ends sqrt(H/(k d_h)) beyond the touchdown of a bed delta/2 lower",
          "[loads][catenary][static][seabed]") {
    // MoorDyn's k = 3e6 Pa/m. Where the line lies, k d_h delta = w: it sinks delta = w/(k d_h) = 4.6 mm (THEORY.md
    // section 10.4). Near the touchdown, with T ~ H and small slopes, the contact part obeys H delta'' = k d_h delta
    // - w, so delta = (w/(k d_h)) (1 - exp((s - s_c)/lambda)) up to the contact's end s_c, lambda = sqrt(H/(k d_h))
    // = 1.45 m, and leaves the bed with the slope delta/lambda; the free catenary beyond, z'' = w/H, is then the
    // parabola whose lowest point lies lambda before s_c and delta/2 below the bed. So the line is, away from the
    // touchdown, the rigid catenary on a bed delta/2 lower (the fairlead delta/2 higher), and its contact ends
    // lambda beyond that catenary's touchdown point: s_c = 408.067 + 1.438 m, lambda less the 1.1 cm that the
    // lower bed moves the touchdown by. Measured on 0.05 m elements over the touchdown zone.
    const catenary rigid(mooring_line(), 800, 180);
    const double k = 3e6, w = submerged_weight(), delta = w / (k * d_h);
    const catenary lowered(mooring_line(), 800, 180 + delta / 2);
    const double lambda = std::sqrt(lowered.horizontal_tension() / (k * d_h));
    const mooring_equilibrium fine = solve_mooring(touchdown_mesh(rigid.laid_length(), 5, 0.05, 21.25), k);
    INFO("delta = " << delta << " m, lambda = " << lambda << " m; the laid line sinks " << fine.sink
                    << " m; contact ends at the rigid s_TD + " << fine.contact_end - rigid.laid_length()
                    << " m, the lowered catenary's s_TD + lambda + "
                    << fine.contact_end - lowered.laid_length() - lambda
                    << " m; T_F / T_F(lowered) - 1 = " << fine.fairlead_tension / lowered.fairlead_tension() - 1
                    << ", T_F / T_F(rigid) - 1 = " << fine.fairlead_tension / rigid.fairlead_tension() - 1);
    // the sink: exact for the laid straight line (uniform penetration, integrated exactly): 1.5e-7 relative
    // measured, the solver's tolerance
    CHECK(std::abs(fine.sink / delta - 1) <= 1e-5);
    // the contact's end: 4.2e-4 m from the prediction (its linearisation, O(slope^2) ~ 1e-5, and the mesh); 2 mm
    CHECK(std::abs(fine.contact_end - (lowered.laid_length() + lambda)) <= 2e-3);
    // ... which the rigid touchdown misses by lambda (the 0.1 m of the stiff bed is not met here, by design)
    CHECK(std::abs(fine.contact_end - rigid.laid_length() - lambda) <= 0.02);
    // T_F: the lowered catenary's to 9.4e-8 measured; the rigid one's differs by 3.3e-5
    CHECK(std::abs(fine.fairlead_tension / lowered.fairlead_tension() - 1) <= 1e-6);
}

TEST_CASE("With friction the anchor keeps the closed form's tension max(H - C_B w L_B, 0)",
          "[loads][catenary][static][seabed][friction]") {
    // The line dragged slowly towards the fairlead (sliding_friction: mu = C_B fully mobilised against the slide)
    // on the stiff bed, 40 elements with a node at the friction closed form's touchdown point and the first one
    // split into 0.02, 0.1, 0.5 and 2.5 m ones at the anchor. The pinned anchor sits on the bed's surface, and the
    // line comes up to it from its sink delta over lambda_A = sqrt(T_A/(k d_h)) (3.4 cm for mu = 0.5, 1.5 cm for
    // mu = 1; the soft bed's boundary layer of the next case, at the anchor): there the bed carries w lambda_A less
    // (Int w exp(-s/lambda_A) ds; the anchor takes it), and so friction mu w lambda_A less, by which T_A exceeds the
    // closed form's (18.3 and 16.1 N measured, 7e-5 and 3e-4 of T_A; 0.13 and 0.22 N from mu w lambda_A). Unsplit,
    // the 21 m first element cannot bend into the bed that fast, loses the bed's support over much of its length,
    // and T_A comes out 3e-3 too high (mu = 0.5).
    const double w = submerged_weight(), k = 3e9;
    for (double mu : {0.5, 1.0}) {
        CAPTURE(mu);
        const catenary rubbing(mooring_line(mu), 800, 180);
        const mooring_equilibrium m = solve_mooring(anchor_graded(rubbing.laid_length(), 40), k, mu);
        const double lambda_A = std::sqrt(rubbing.anchor_tension() / (k * d_h));
        INFO("closed form: H = " << rubbing.horizontal_tension() << " N, L_B = " << rubbing.laid_length()
                                 << " m, T_A = " << rubbing.anchor_tension() << " N; finite elements: T_A = "
                                 << m.anchor_tension << " N (" << m.anchor_tension - rubbing.anchor_tension()
                                 << " N; mu w lambda_A = " << mu * w * lambda_A << " N), T_F relative error "
                                 << m.fairlead_tension / rubbing.fairlead_tension() - 1 << ", " << m.iterations
                                 << " iterations");
        // 1 N: the laid tension's error below (0.1 N) and the boundary layer's linearisation
        CHECK(std::abs(m.anchor_tension - rubbing.anchor_tension() - mu * w * lambda_A) <= 1.0);
        CHECK(std::abs(m.fairlead_tension / rubbing.fairlead_tension() - 1) <= 1e-6);  // 1.3e-7 measured
        CHECK(m.anchor_tension < 0.6 * rubbing.horizontal_tension());  // the friction is there: 0.55 H, 0.11 H
        // the tension's build-up along the laid part, T = H - C_B w (L_B - s): the element's axial force at 1/4, 1/2
        // and 3/4 of L_B (the laid line's x(s) is quadratic, which the cubic holds exactly)
        double worst = 0;
        for (int i = 0; i < 3; ++i)
            worst = std::max(worst, std::abs(m.laid_tension[i] - rubbing.tension((i + 1) * rubbing.laid_length() / 4)));
        INFO("largest error of the laid part's tension " << worst << " N");
        CHECK(worst <= 1.0);  // 0.10 and 0.12 N measured, below 1e-6 of the tension there
    }
}

TEST_CASE("The mooring line's statics in space, in an inclined vertical plane, are the planar ones",
          "[loads][catenary][static][spatial]") {
    // The spatial cable started on the spatial placement of the catenary (30 degrees off the x axis, gravity along
    // -z) on the soft bed, 40 elements with a node at the touchdown point: the same equilibrium as in the plane, to
    // the round-off that the rotated coordinates propagate through Newton's method (|q| ~ 1e3 m): 8e-15 and 1e-14
    // relative on the end tensions measured, the sink and the contact's end to the last digit; bounds 1e-9 (the
    // solver's tolerance 1e-12 of |q|, which a difference in the iterates could leave) and the scan's 1e-6 m
    const catenary rigid(mooring_line(), 800, 180);
    const aancf::line_mesh<double> mesh = mesh_with_node_at(rigid.laid_length(), 40);
    const mooring_equilibrium planar = solve_mooring<2>(mesh, 3e6), spatial = solve_mooring<3>(mesh, 3e6);
    INFO("T_F planar " << planar.fairlead_tension << " N, spatial " << spatial.fairlead_tension
                       << " N; contact ends at " << planar.contact_end << " and " << spatial.contact_end << " m; sink "
                       << planar.sink << " and " << spatial.sink << " m; " << planar.iterations << " and "
                       << spatial.iterations << " iterations; differences "
                       << spatial.fairlead_tension / planar.fairlead_tension - 1 << " (T_F, relative), "
                       << spatial.anchor_tension / planar.anchor_tension - 1 << " (T_A), " << spatial.sink - planar.sink
                       << " m (sink), " << spatial.contact_end - planar.contact_end << " m (contact end)");
    CHECK(std::abs(spatial.fairlead_tension / planar.fairlead_tension - 1) <= 1e-9);
    CHECK(std::abs(spatial.anchor_tension / planar.anchor_tension - 1) <= 1e-9);
    CHECK(std::abs(spatial.sink - planar.sink) <= 1e-9);
    CHECK(std::abs(spatial.contact_end - planar.contact_end) <= 1e-6);
}

namespace {
// The mooring line for the straight starts: MoorDyn's bed (k = 3e6 Pa/m), 40 uniform elements, bending stiffness EI,
// optionally in a uniform current U along +x with the scenario's drag (C_dn = 1.2, C_dt = 0.05; v = 0 in statics,
// so the drag is the static load of U). The anchor is pinned; the fairlead's node follows a prescribed_position
// from `laid_end` (t = 0) to the fairlead (t >= 1), so that the same discrete equations serve the start on the bed
// and, at t = 1, the catenary start.
struct line_in_water {
    static constexpr int elements = 40;
    static vec2 laid_end() { return vec2(line_length * (1 + laid_stretch), bed_height); }
    static constexpr double laid_stretch = 1e-3;  // the laid start's tension EA 1e-3 = 7.5e5 N ~ 1.6 H
    double current;
    aancf::water<double, 2> sea;
    aancf::seabed<double, 2> bed;
    mooring_problem<2> cable;

    line_in_water(double EI, double U)
        : current(U),
          sea(rho_w, gravity, 0.0, aancf::water_current<double, 2>::uniform(vec2(U, 0))),
          bed(gravity, bed_height, 3e6, 3e5),
          cable(aancf::line_mesh<double>(line_length, elements),
                aancf::cable_properties<double>::resultants(EA, EI, rho_A)) {
        cable.set_gravity(gravity);
        cable.add_line_load(aancf::buoyancy<double, 2>(sea, d_h));
        if (U != 0) cable.add_line_load(aancf::morison_drag<double, 2>(sea, d_h, 1.2, 0.05));
        aancf::add_seabed_contact(cable, bed, d_h);
        cable.add_constraint(aancf::pinned_node<double, 2>(cable.start_node_id(), anchor));
        cable.add_constraint(aancf::prescribed_position<double, 2>(
            cable.end_node_id(), laid_end(), fairlead - laid_end(), aancf::time_function<double>::ramp(0, 1)));
    }
    // straight from the anchor along d with |r_x| = 1 + stretch: the chord start (d toward the fairlead, stretch
    // = chord / L - 1, which puts the end on the fairlead) or the laid one (d = x, laid_stretch)
    Eigen::VectorXd straight(const vec2& d, double stretch) const {
        Eigen::VectorXd q = cable.straight_configuration(anchor, d);
        for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
            q.segment<2>(4 * j) = anchor + cable.mesh().node_at(j).s * (1 + stretch) * d.normalized();
            q.segment<2>(4 * j + 2) = (1 + stretch) * d.normalized();
        }
        return q;
    }
    Eigen::VectorXd catenary_start() const {
        const aancf::catenary_plane<double, 2> plane(anchor, fairlead, gravity);
        return aancf::catenary_nodal_coordinates(catenary(mooring_line(), plane.span(), plane.height()), plane,
                                                 cable.mesh());
    }
    // the supports' forces on the cable at time t, R = -Phi_q^T mu: [R_A; R_F]
    std::pair<vec2, vec2> reactions(double t, const aancf::static_result& r) const {
        Eigen::VectorXd phi;
        Eigen::SparseMatrix<double> jacobian = cable.constraint_jacobian_pattern();
        cable.constraints(t, r.q, phi, jacobian);
        const Eigen::VectorXd R = -(jacobian.transpose() * r.multipliers);
        return {R.segment<2>(0), R.segment<2>(R.size() - 4)};
    }
    // the tangent K at q with the supported positions' rows and columns removed (the pinned nodes' positions):
    // the stiffness of the motions the supports leave free; its lowest eigenvalues
    Eigen::VectorXd free_stiffness_eigenvalues(double t, const Eigen::VectorXd& q) const {
        Eigen::VectorXd Q;
        Eigen::SparseMatrix<double> A = cable.iteration_matrix_pattern(false);
        cable.forces_and_iteration_matrix(t, q, Eigen::VectorXd::Zero(q.size()), 0.0, 0.0, 1.0, false, Q, A);
        const Eigen::MatrixXd K(A);
        const int n = static_cast<int>(K.rows());
        std::vector<int> free;
        for (int i = 2; i < n; ++i)
            if (i != n - 4 && i != n - 3) free.push_back(i);
        Eigen::MatrixXd K_free(free.size(), free.size());
        for (std::size_t a = 0; a < free.size(); ++a)
            for (std::size_t b = 0; b < free.size(); ++b) K_free(a, b) = K(free[a], free[b]);
        return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>((K_free + K_free.transpose()) / 2).eigenvalues();
    }
    // the end of the contact interval that starts on the laid part (from s = 200 m)
    double contact_end(const Eigen::VectorXd& q) const {
        return contact_end_from([&](double s) { return bed.penetration(cable.position(q, s)); }, 200.0);
    }
};

// What a static solve (or a sequence of them) needed: the static_result counters summed.
struct solver_effort {
    int solves = 0, load_steps = 0, rejected_steps = 0, iterations = 0;
    void add(const aancf::static_result& r) {
        ++solves;
        load_steps += r.load_steps;
        rejected_steps += r.rejected_steps;
        iterations += r.iterations;
    }
};

// The laid start: the line straight on the bed from the anchor (stretch 1e-3, in tension, so that EI = 0 is well
// posed) with the fairlead's node at laid_end, solved at t = 0 (gravity, buoyancy and the bed by load stepping),
// then the fairlead brought up to its place in `raises` equal moves of its prescribed_position (t = k / raises),
// each solve from the previous equilibrium moved by the tangent predictor: dq from [K Phi_q^T; Phi_q 0] [dq; dmu]
// = [0; -Phi(q, t_k)], the supports' new place met exactly (they are linear in q) and the rest of the line
// following it elastically.
aancf::static_result raise_fairlead(line_in_water& line, int raises, solver_effort& effort) {
    aancf::static_options options;
    Eigen::VectorXd q = line.straight(vec2(1, 0), line_in_water::laid_stretch);
    aancf::static_result result;
    for (int k = 0; k <= raises; ++k) {
        options.time = double(k) / raises;
        if (k > 0) {
            Eigen::VectorXd Q, phi;
            Eigen::SparseMatrix<double> A = line.cable.iteration_matrix_pattern(false);
            Eigen::SparseMatrix<double> J = line.cable.constraint_jacobian_pattern();
            line.cable.forces_and_iteration_matrix(options.time, q, Eigen::VectorXd::Zero(q.size()), 0.0, 0.0, 1.0,
                                                   false, Q, A);
            line.cable.constraints(options.time, q, phi, J);
            const Eigen::Index n = q.size(), m = phi.size();
            Eigen::MatrixXd saddle = Eigen::MatrixXd::Zero(n + m, n + m);
            saddle.topLeftCorner(n, n) = Eigen::MatrixXd(A);
            saddle.topRightCorner(n, m) = Eigen::MatrixXd(J).transpose();
            saddle.bottomLeftCorner(m, n) = Eigen::MatrixXd(J);
            Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
            rhs.tail(m) = -phi;
            q += saddle.partialPivLu().solve(rhs).head(n);
        }
        result = aancf::static_solver<>(options).solve(line.cable, q);
        effort.add(result);
        q = result.q;
    }
    return result;
}

// The drag f = 1/2 rho_w d_h C_dn |v_rn| v_rn + 1/2 rho_w pi d_h C_dt |v_rt| v_rt on v_r = U (v = 0) and the bed's
// k d_h max(0, delta), integrated along the cable at the configuration q by composite Simpson on 0.05 m intervals,
// independently of the loads' own element quadrature; and the bed's force by its own rule (8 Gauss points per
// element, add_seabed_contact's), evaluated here from the penetration alone.
struct integrated_loads {
    vec2 drag = vec2::Zero();
    double bed = 0, bed_gauss = 0;
};
integrated_loads integrate_loads(const line_in_water& line, const Eigen::VectorXd& q) {
    const int intervals = 17000;  // 0.05 m
    const double h = line_length / intervals, k_d = 3e6 * d_h;
    const auto bed_force = [&](double s) {
        return k_d * std::max(0.0, line.bed.penetration(line.cable.position(q, s)));
    };
    integrated_loads out;
    for (int i = 0; i <= intervals; ++i) {
        const double s = i * h, weight = (i == 0 || i == intervals) ? 1 : (i % 2 ? 4 : 2);
        const vec2 t = line.cable.slope(q, s).normalized(), U(line.current, 0);
        const vec2 v_rt = U.dot(t) * t, v_rn = U - v_rt;
        out.drag += weight * h / 3 *
                    (rho_w * d_h * 1.2 / 2 * v_rn.norm() * v_rn + rho_w * M_PI * d_h * 0.05 / 2 * v_rt.norm() * v_rt);
        out.bed += weight * h / 3 * bed_force(s);
    }
    const auto rule = aancf::gauss_legendre_unit<double>(8);
    const aancf::line_mesh<double>& mesh = line.cable.mesh();
    for (std::size_t e = 0; e + 1 < mesh.node_count(); ++e)
        for (std::size_t i = 0; i < rule.points.size(); ++i)
            out.bed_gauss += rule.weights[i] * mesh.element_length(e) *
                             bed_force(mesh.element_start(e) + rule.points[i] * mesh.element_length(e));
    return out;
}
}  // namespace

TEST_CASE("From the chord a straight start finds the arch: refused for the chain, an unstable equilibrium with EI",
          "[loads][catenary][static][straight]") {
    // The straight start between the supports is the chord from the anchor to the fairlead, 820.0 m for an 850 m
    // line: compressed to stretch = 820.0 / 850 - 1 = -3.5 %, so that both supports hold their nodes where it puts
    // them. The chain (EI = 0) has no stiffness across a compressed element: check_model refuses the start, naming
    // the element and its strain, and nothing is solved.
    const vec2 chord = fairlead - anchor;
    const double stretch = chord.norm() / line_length - 1;
    line_in_water chain(0.0, 0.0);
    aancf::static_options at_fairlead;
    at_fairlead.time = 1;
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(aancf::static_solver<>(at_fairlead).solve(chain.cable, chain.straight(chord, stretch)),
                      Contains("pure cable (EI = 0)") && Contains("slack element") && Contains("element 0") &&
                          Contains("-0.0352941"));
    // With the EI = 2e5 N m^2 the start is admissible and Newton converges at once (1 load step, 4
    // iterations measured) -- to the other equilibrium of the same equations next to the chord: the arch, the line
    // carrying its weight as an inverted catenary 3.5 m above the chord under the thrust EA |stretch| = 2.66e7 N
    // (the fairlead pushes along the chord, 2.65e7 N measured, against the 4.8e5 N it pulls in the hanging
    // equilibrium). It is unstable: the stiffness of the motions the supports leave free has negative eigenvalues
    // (80 of 160 measured; the hanging equilibrium's are all positive, the least 2.1e3 N/m). Load stepping does not
    // leave this branch (it starts at the chord for f -> 0; 5 load steps, 16 iterations with 10), so the chord is no
    // start for the hanging line.
    line_in_water bending(2.0e5, 0.0);
    const aancf::static_result arch =
        aancf::static_solver<>(at_fairlead).solve(bending.cable, bending.straight(chord, stretch));
    const aancf::static_result hanging =
        aancf::static_solver<>(at_fairlead).solve(bending.cable, bending.catenary_start());
    const vec2 R_F_arch = bending.reactions(1, arch).second, R_F = bending.reactions(1, hanging).second;
    const Eigen::VectorXd arch_eigenvalues = bending.free_stiffness_eigenvalues(1, arch.q),
                          hanging_eigenvalues = bending.free_stiffness_eigenvalues(1, hanging.q);
    const long unstable = (arch_eigenvalues.array() < 0).count();
    INFO("arch: " << arch.load_steps << " load steps, " << arch.iterations << " iterations, R_F = "
                  << R_F_arch.transpose() << " N (along the chord " << R_F_arch.dot(chord.normalized())
                  << " N), mid-span " << bending.cable.position(arch.q, line_length / 2).transpose() << " m, "
                  << unstable << " negative eigenvalues (least " << arch_eigenvalues(0) << " N/m)\n  hanging: R_F = "
                  << R_F.transpose() << " N, least eigenvalue " << hanging_eigenvalues(0) << " N/m");
    CHECK(R_F_arch.dot(chord.normalized()) < 0.9 * EA * stretch);  // a thrust of at least 0.9 EA |stretch|
    CHECK(unstable > 0);
    CHECK(hanging_eigenvalues(0) > 0);
    CHECK(std::abs(R_F.norm() / R_F_arch.norm()) < 0.05);
    // gravity, buoyancy and the bed stepped in from a tenth of the load: the same arch (to the solver's tolerance)
    aancf::static_options stepped = at_fairlead;
    stepped.load_steps = 10;
    const aancf::static_result arch_stepped =
        aancf::static_solver<>(stepped).solve(bending.cable, bending.straight(chord, stretch));
    INFO("stepped: " << arch_stepped.load_steps << " load steps, " << arch_stepped.rejected_steps << " rejected, "
                     << arch_stepped.iterations << " iterations");
    CHECK((arch_stepped.q - arch.q).lpNorm<Eigen::Infinity>() <= 1e-7);
}

TEST_CASE(
    "From the line laid straight on the bed, the fairlead brought up, statics reach the catenary start's "
    "equilibrium, also in a current",
    "[loads][catenary][static][straight]") {
    // The laid start (raise_fairlead) with the EI = 2.0e5 N m^2 and a small EI = 1e3 N m^2, in still water
    // and in a uniform current of 0.5 m/s along +x (towards the fairlead) or -x. The chain (EI = 0) is not reached
    // this way directly: the fairlead comes 50.85 m closer to the anchor, which the predictor's first, elastic step
    // takes as compression of the laid line (strain -5e-3 at the anchor with 10 raises), and check_model refuses
    // its slack start (checked below; the chain is reached from the small EI's equilibrium, below). With EI > 0 a
    // compressed predictor is admissible and Newton restores the tension. 10 raises of 18 m up and 5 m in: every
    // solve converged in 1 load step without a rejection (11 solves, 142-163 iterations measured); with 20 raises
    // the same; with 2 a raise's Newton falls onto another equilibrium of the discrete equations, a line folded
    // back on itself (strain -0.11 somewhere, nodes 92 m off, 7.8e6 N at the fairlead), so the raises are kept
    // short: 5 or more reached the hanging line in every case tried (EI = 2e5 and 1e3 N m^2, 5 to 40 raises).
    // Both starts are Newton-converged solutions of the same discrete equations to the solver's default tolerance
    // (its last correction <= 1e-10 |q|_inf = 8.5e-8 m, and Newton converges quadratically below that): the node
    // positions agree to 1.5e-13 - 4.8e-13 m measured, the fairlead's reaction to 6e-16 - 7e-15 relative; bounds
    // 1e-7 m and 1e-8, and 1e-6 m for the contact's end (bisected to 1e-9 m).
    for (double EI : {2.0e5, 1.0e3})
        for (double U : {0.0, 0.5, -0.5}) {
            CAPTURE(EI, U);
            line_in_water line(EI, U);
            solver_effort raised, from_catenary;
            const aancf::static_result laid = raise_fairlead(line, 10, raised);
            aancf::static_options at_fairlead;
            at_fairlead.time = 1;
            const aancf::static_result reference =
                aancf::static_solver<>(at_fairlead).solve(line.cable, line.catenary_start());
            from_catenary.add(reference);
            const auto [R_A, R_F] = line.reactions(1, laid);
            const auto [R_A_ref, R_F_ref] = line.reactions(1, reference);
            double position_difference = 0;
            for (std::size_t j = 0; j < line.cable.mesh().node_count(); ++j)
                position_difference =
                    std::max(position_difference, (laid.q.segment<2>(4 * j) - reference.q.segment<2>(4 * j)).norm());
            const double touchdown = line.contact_end(laid.q), touchdown_ref = line.contact_end(reference.q);
            INFO("laid start: " << raised.solves << " solves, " << raised.load_steps << " load steps, "
                                << raised.rejected_steps << " rejected, " << raised.iterations
                                << " iterations; catenary start: " << from_catenary.load_steps << " load steps, "
                                << from_catenary.rejected_steps << " rejected, " << from_catenary.iterations
                                << " iterations\n  R_F = " << R_F.transpose()
                                << " N (catenary start: " << R_F_ref.transpose() << "), R_A = " << R_A.transpose()
                                << " N; contact ends at " << touchdown << " m (" << touchdown - touchdown_ref
                                << " m); R_F relative difference " << (R_F - R_F_ref).norm() / R_F_ref.norm()
                                << "; largest node distance " << position_difference << " m");
            CHECK((R_F - R_F_ref).norm() <= 1e-8 * R_F_ref.norm());
            CHECK((R_A - R_A_ref).norm() <= 1e-8 * R_F_ref.norm());
            CHECK(position_difference <= 1e-7);
            CHECK(std::abs(touchdown - touchdown_ref) <= 1e-6);
            CHECK(raised.rejected_steps == 0);
            CHECK(raised.iterations <= 20 * raised.solves);
            // 20 raises: the same equilibrium
            line_in_water again(EI, U);
            solver_effort finer;
            const aancf::static_result laid_finer = raise_fairlead(again, 20, finer);
            CHECK((laid_finer.q - laid.q).lpNorm<Eigen::Infinity>() <= 1e-7);

            // The balance of the whole line: the reactions, the weight in water w L (gravity less buoyancy, per
            // reference length), the bed's support and the drag, integrated independently of the loads' own assembly
            // (integrate_loads). The bed is frictionless, so the horizontal sum of the reactions is minus the drag
            // along the cable: 2.7e-7 N of 1.7e3 N at most measured, the 5-point Gauss rule of the drag on a smooth
            // integrand against Simpson's; bound 1e-6 of the drag. Vertically the bed's force integrated by its own
            // 8-point rule closes the balance to round-off (6e-12 of w L measured; bound 1e-8); Simpson's integral of
            // it differs by 1.3e2 - 6.7e2 N (up to 7.4e-4 w L): the 8 points of the element that holds the touchdown do
            // not resolve the kink of max(0, delta) there (THEORY.md section 10.4), an error of the bed's quadrature
            // that the equilibrium carries.
            const integrated_loads loads = integrate_loads(line, laid.q);
            const vec2 reactions = R_A + R_F;
            const double w_L = submerged_weight() * line_length;
            const double vertical = reactions(1) + loads.bed_gauss + loads.drag(1) - w_L;
            INFO("drag " << loads.drag.transpose() << " N, bed " << loads.bed_gauss << " N (Simpson " << loads.bed
                         << " N), w L = " << w_L << " N; R_A + R_F = " << reactions.transpose()
                         << " N; horizontal misfit " << reactions(0) + loads.drag(0) << " N, vertical " << vertical
                         << " N (with Simpson's bed " << vertical - loads.bed_gauss + loads.bed << " N)");
            CHECK(std::abs(reactions(0) + loads.drag(0)) <= 1e-6 * std::max(std::abs(loads.drag(0)), 1.0));
            CHECK(std::abs(vertical) <= 1e-8 * w_L);
            CHECK(std::abs(loads.bed - loads.bed_gauss) <= 1e-3 * w_L);
            if (U != 0) CHECK(std::abs(loads.drag(0)) > 1000);  // the current's drag is there: 1.7e3 N measured
        }
    // The chain by the same way: the first raise's predictor compresses the laid line, and check_model says so
    line_in_water chain(0.0, 0.0);
    solver_effort effort;
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(raise_fairlead(chain, 10, effort), Contains("pure cable (EI = 0)") && Contains("slack element"));
    CHECK(effort.solves == 1);  // the laid line on the bed was solved; the raise was refused

    // ... but the chain is reached through a bending line: the equilibrium of the line with the small EI = 1e3 N m^2
    // from the laid start is in tension everywhere (strain >= 6e-4), an admissible start for EI = 0, from which
    // Newton converges to the chain's equilibrium, the catenary start's to round-off (3e-13 m measured; bounds as
    // above)
    for (double U : {0.0, 0.5}) {
        CAPTURE(U);
        line_in_water bending(1.0e3, U), chain_in_water(0.0, U);
        solver_effort raised;
        const aancf::static_result bent = raise_fairlead(bending, 10, raised);
        aancf::static_options at_fairlead;
        at_fairlead.time = 1;
        const aancf::static_result chain_equilibrium =
            aancf::static_solver<>(at_fairlead).solve(chain_in_water.cable, bent.q);
        const aancf::static_result reference =
            aancf::static_solver<>(at_fairlead).solve(chain_in_water.cable, chain_in_water.catenary_start());
        const vec2 R_F = chain_in_water.reactions(1, chain_equilibrium).second,
                   R_F_ref = chain_in_water.reactions(1, reference).second;
        const double difference = (chain_equilibrium.q - reference.q).lpNorm<Eigen::Infinity>();
        INFO("bending line: " << raised.iterations << " iterations in " << raised.solves
                              << " solves; the chain from it: " << chain_equilibrium.load_steps << " load steps, "
                              << chain_equilibrium.rejected_steps << " rejected, " << chain_equilibrium.iterations
                              << " iterations; |q - q_catenary| = " << difference << " m, R_F = " << R_F.transpose()
                              << " N (catenary start " << R_F_ref.transpose() << ")");
        CHECK(difference <= 1e-7);
        CHECK((R_F - R_F_ref).norm() <= 1e-8 * R_F_ref.norm());
        CHECK(chain_equilibrium.rejected_steps == 0);
    }
}

}  // namespace mooring_statics_test

// Cost of one planar ANCF cable element (include/aancf/element/ancf_cable.hpp), per evaluation:
//   - internal_forces              Q = Q_e + Q_d
//   - internal_forces_and_tangents Q, K = -dQ/de and D = -dQ/de_dot (analytic)
//   - the forward-mode automatic-differentiation tangent of the same element: the element instantiated
//     with Scalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, 8, 1>>, seeded with de/de = I, so that
//     K = -dQ/de comes column-wise out of the derivatives of Q (D would need a second sweep; not timed).
// for each of the four strain policy combinations, as the median over repeats of a batch of varied
// states, in nanoseconds per element. A checksum of the results is printed so that the work cannot be
// optimised away.
//
//     element_bench [batch size = 20000] [repeats = 15]
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <type_traits>
#include <vector>

#include "aancf/element/ancf_cable.hpp"

using ad_scalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, 8, 1>>;

namespace {

using vec8 = Eigen::Matrix<double, 8, 1>;
using mat8 = Eigen::Matrix<double, 8, 8>;
using ad_vec8 = Eigen::Matrix<ad_scalar, 8, 1>;

// The paper's cable (THEORY.md sections 5.1 and 5.2): E = 2e9 Pa, rho = 7800 kg/m^3, d = 1 cm, C = 0.1 s, and an
// element of 0.5 m (the 6-element mesh of the 3 m cable).
const double element_length = 0.5;
const auto cable = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);

// Straight elements in random directions perturbed by ~10 %, with random velocities: varied states, so
// that neither the branch predictor nor the caches see the same numbers every time.
struct states {
    std::vector<vec8> e, e_dot;
};

states make_states(int count) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1, 1);
    states s;
    for (int i = 0; i < count; ++i) {
        const double angle = 3 * u(rng);
        const Eigen::Vector2d t(std::cos(angle), std::sin(angle)), p0(u(rng), u(rng));
        vec8 e, v;
        e << p0, t, p0 + element_length * t, t;
        for (int k = 0; k < 8; ++k) {
            const bool position = (k / 2) % 2 == 0;
            e(k) += 0.1 * u(rng) * (position ? element_length : 1.0);
            v(k) = u(rng) * (position ? 1.0 : 2.0);
        }
        s.e.push_back(e);
        s.e_dot.push_back(v);
    }
    return s;
}

// Wall time of one call of batch(), in nanoseconds per element of a batch of `batch_size`.
template <class Batch>
double ns_per_element(Batch&& batch, int batch_size) {
    const auto start = std::chrono::steady_clock::now();
    batch();
    const auto stop = std::chrono::steady_clock::now();
    return std::chrono::duration<double, std::nano>(stop - start).count() / batch_size;
}

double median(std::vector<double> samples) {
    const auto middle = samples.begin() + samples.size() / 2;
    std::nth_element(samples.begin(), middle, samples.end());
    return *middle;
}

// Q and K = -dQ/de of the AD-instantiated element at (e, e_dot): e seeded with unit derivatives.
template <class ADElement>
void autodiff_tangent(const ADElement& element, const vec8& e, const vec8& e_dot, vec8& Q, mat8& K) {
    ad_vec8 e_ad, e_dot_ad, Q_ad;
    for (int j = 0; j < 8; ++j) {
        e_ad(j) = ad_scalar(e(j), 8, j);
        e_dot_ad(j) = ad_scalar(e_dot(j));  // constant: zero derivatives
    }
    element.internal_forces(e_ad, e_dot_ad, Q_ad);
    for (int i = 0; i < 8; ++i) {
        Q(i) = Q_ad(i).value();
        K.row(i) = -Q_ad(i).derivatives().transpose();
    }
}

aancf::cable_properties<ad_scalar> to_ad(const aancf::cable_properties<double>& p) {
    aancf::cable_properties<ad_scalar> out;
    out.EA = p.EA;
    out.EI = p.EI;
    out.rhoA = p.rhoA;
    out.damping_axial = p.damping_axial;
    out.damping_bending = p.damping_bending;
    return out;
}

struct timings {
    double forces, tangents, autodiff, autodiff_error;
};

template <class Axial, class Bending>
timings run(const states& s, int repeats, double& checksum) {
    const aancf::ancf_cable_element<double, Axial, Bending> element(element_length, cable);
    const aancf::ancf_cable_element<ad_scalar, Axial, Bending> ad_element(ad_scalar(element_length), to_ad(cable));
    const int n = static_cast<int>(s.e.size());
    vec8 Q;
    mat8 K, D;
    timings t{};

    auto forces_only = [&] {
        for (int i = 0; i < n; ++i) {
            element.internal_forces(s.e[i], s.e_dot[i], Q);
            checksum += Q(i % 8);
        }
    };
    auto analytic = [&] {
        for (int i = 0; i < n; ++i) {
            element.internal_forces_and_tangents(s.e[i], s.e_dot[i], Q, K, D);
            checksum += Q(i % 8) + K(i % 8, (i + 3) % 8) + D(i % 8, i % 8);
        }
    };
    auto automatic = [&] {
        for (int i = 0; i < n; ++i) {
            autodiff_tangent(ad_element, s.e[i], s.e_dot[i], Q, K);
            checksum += Q(i % 8) + K(i % 8, (i + 3) % 8);
        }
    };
    // the three kernels take turns in every repeat, so that a change of machine load between repeats
    // (other processes, clock scaling) affects all three alike and the ratio less
    std::vector<double> forces_ns, analytic_ns, automatic_ns;
    for (int r = 0; r < repeats; ++r) {
        forces_ns.push_back(ns_per_element(forces_only, n));
        analytic_ns.push_back(ns_per_element(analytic, n));
        automatic_ns.push_back(ns_per_element(automatic, n));
    }
    t.forces = median(forces_ns);
    t.tangents = median(analytic_ns);
    t.autodiff = median(automatic_ns);

    // the two tangents must agree (to rounding), or the comparison compares different things
    t.autodiff_error = 0;
    for (int i = 0; i < std::min(n, 100); ++i) {
        vec8 Q_ad;
        mat8 K_ad;
        element.internal_forces_and_tangents(s.e[i], s.e_dot[i], Q, K, D);
        autodiff_tangent(ad_element, s.e[i], s.e_dot[i], Q_ad, K_ad);
        t.autodiff_error = std::max(t.autodiff_error, (K_ad - K).cwiseAbs().maxCoeff() / K.cwiseAbs().maxCoeff());
        t.autodiff_error = std::max(t.autodiff_error, (Q_ad - Q).cwiseAbs().maxCoeff() / Q.cwiseAbs().maxCoeff());
    }
    return t;
}

}  // namespace

int main(int argc, char** argv) {
    const int batch = argc > 1 ? std::atoi(argv[1]) : 20000;
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 15;
    if (batch < 1 || repeats < 1) {
        std::fprintf(stderr, "usage: %s [batch size >= 1] [repeats >= 1]\n", argv[0]);
        return 2;
    }
    const states s = make_states(batch);
    const auto orders = aancf::quadrature_orders{};
    std::printf(
        "ANCF cable element, L = %g m, quadrature %d axial / %d bending points; median of %d batches of %d"
        " states, ns per element\n",
        element_length, orders.axial, orders.bending, repeats, batch);
#ifndef NDEBUG
    std::printf("(built without NDEBUG: Eigen's assertions are on, the timings are pessimistic)\n");
#endif
    std::printf("%-26s %12s %16s %14s %8s %12s\n", "policy (axial/bending)", "forces", "forces+K+D", "AD forces+K",
                "AD/K+D", "|K_AD-K|");

    double checksum = 0;
    bool agree = true;
    auto report = [&](const char* axial, const char* bending, const timings& t) {
        char name[64];
        std::snprintf(name, sizeof name, "%s/%s", axial, bending);
        std::printf("%-26s %12.1f %16.1f %14.1f %8.2f %12.1e\n", name, t.forces, t.tangents, t.autodiff,
                    t.autodiff / t.tangents, t.autodiff_error);
        agree = agree && t.autodiff_error < 1e-12;
    };
    using namespace aancf;
    report(green_lagrange_strain::name, geometric_curvature::name,
           run<green_lagrange_strain, geometric_curvature>(s, repeats, checksum));
    report(green_lagrange_strain::name, material_curvature::name,
           run<green_lagrange_strain, material_curvature>(s, repeats, checksum));
    report(engineering_strain::name, geometric_curvature::name,
           run<engineering_strain, geometric_curvature>(s, repeats, checksum));
    report(engineering_strain::name, material_curvature::name,
           run<engineering_strain, material_curvature>(s, repeats, checksum));
    std::printf(
        "AD/K+D: the AD tangent gives Q and K only (D would need a second sweep), the analytic one Q, K and D\n");
    std::printf("checksum %.17g\n", checksum);
    if (!agree) {
        std::fprintf(stderr, "error: the AD and the analytic tangents differ by more than 1e-12\n");
        return 1;
    }
    return 0;
}

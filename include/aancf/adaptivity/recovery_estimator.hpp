#pragma once
/// @file recovery_estimator.hpp
/// The recovered-curvature (Zienkiewicz-Zhu type) estimator (THEORY.md section 6, Eq. 6.2). The curvature of
/// the cubic Hermite element is superconvergent at the two Gauss points of each element (the second
/// derivative of the Hermite interpolant's error, f''''/24 d^2/dx^2 [(x - a)^2 (x - b)^2], vanishes there).
/// On the patch of element e and its neighbours a smooth curvature is fitted through those samples,
///
///     kappa*_e(s) = least-squares polynomial of degree 2 in s through kappa_h at the patch's Gauss points,  (6.2a)
///
/// one degree higher than the element's nearly linear curvature, and
///
///     eta_e^2 = EI Int_e (kappa*_e - kappa_h)^2 ds      [J]                                               (6.2b)
///
/// with 4 Gauss points (eta in J^(1/2)). At the ends of the cable the patch has two elements; a one-element
/// mesh fits a line through its two samples. Under uniform refinement of a smooth shape kappa* - kappa is of
/// higher order than kappa_h - kappa, so the global (sum eta_e^2)^(1/2) converges like the true error,
/// O(h^2), and their ratio tends to 1.
///
/// merged_indicator() integrates (6.2b) over the pair with the merged cubic in place of kappa_h and each
/// element's own kappa* (the best estimate of the true curvature there): the error the merged element would
/// make. split_fraction() divides where the density (kappa* - kappa_h)^2 is split evenly.
///
///     aancf::recovery_estimator estimator;
///     estimator.indicators(ctx, eta);           // eta[e] [J^(1/2)]
///
/// The estimator keeps the fits of its last indicators() call (no other state).
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"
#include "aancf/element/quadrature.hpp"

namespace aancf {

class recovery_estimator {
public:
    recovery_estimator() : integration_(gauss_legendre_unit<double>(4)) {}

    template <class Problem>
    void indicators(const adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        using element_type = typename Problem::element_type;
        const auto& mesh = ctx.mesh();
        const std::size_t n = ctx.element_count();
        // kappa_h at the two Gauss points of every element
        const double offset = 0.5 / std::sqrt(3.0);
        samples_.resize(2 * n);
        sample_s_.resize(2 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const double L = mesh.element_length(i);
            const auto e = ctx.element_coordinates(i);
            for (int k = 0; k < 2; ++k) {
                const double x = L * (k == 0 ? 0.5 - offset : 0.5 + offset);
                samples_[2 * i + k] = curvature_of_cubic<element_type>(e, x, L);
                sample_s_[2 * i + k] = mesh.element_start(i) + x;
            }
        }
        fits_.resize(n);
        eta.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t first = i > 0 ? i - 1 : 0, last = i + 1 < n ? i + 1 : i;
            fits_[i] = fit(mesh.element_start(i) + mesh.element_length(i) / 2, mesh.element_length(i), 2 * first,
                           2 * (last + 1));
            const double L = mesh.element_length(i), s0 = mesh.element_start(i);
            const auto e = ctx.element_coordinates(i);
            double integral = 0;
            for (std::size_t g = 0; g < integration_.size(); ++g) {
                const double x = integration_.points[g] * L;
                const double d = fits_[i](s0 + x) - curvature_of_cubic<element_type>(e, x, L);
                integral += integration_.weights[g] * L * d * d;
            }
            eta[i] = std::sqrt(bending_stiffness(ctx, i) * integral);
        }
    }

    /// (6.2b) over the pair, with the merged cubic through nodes i and i + 2 against kappa*_i and kappa*_{i+1}.
    template <class Problem>
    double merged_indicator(const adaptation_context<Problem>& ctx, std::size_t i, const std::vector<double>&) const {
        using element_type = typename Problem::element_type;
        const auto& mesh = ctx.mesh();
        const double s0 = mesh.element_start(i);
        const double L = mesh.element_length(i) + mesh.element_length(i + 1);
        Eigen::Matrix<double, 8, 1> merged;
        merged << ctx.q.template segment<4>(static_cast<Eigen::Index>(4 * i)),
            ctx.q.template segment<4>(static_cast<Eigen::Index>(4 * (i + 2)));
        double integral = 0;
        for (std::size_t k = i; k <= i + 1; ++k) {
            const double Lk = mesh.element_length(k), sk = mesh.element_start(k);
            for (std::size_t g = 0; g < integration_.size(); ++g) {
                const double s = sk + integration_.points[g] * Lk;
                const double d = fits_[k](s) - curvature_of_cubic<element_type>(merged, s - s0, L);
                integral += integration_.weights[g] * Lk * d * d;
            }
        }
        return std::sqrt(bending_stiffness(ctx, i) * integral);
    }

    /// Divides where (kappa*_e - kappa_h)^2 is split evenly along the element.
    template <class Problem>
    double split_fraction(const adaptation_context<Problem>& ctx, std::size_t i) const {
        using element_type = typename Problem::element_type;
        const double L = ctx.mesh().element_length(i), s0 = ctx.mesh().element_start(i);
        const auto e = ctx.element_coordinates(i);
        return equidistributing_fraction([&](double xi) {
            const double d = fits_[i](s0 + xi * L) - curvature_of_cubic<element_type>(e, xi * L, L);
            return d * d;
        });
    }

    /// The recovered curvature kappa*_e at material coordinate s, from the last indicators() call [1/m].
    double recovered_curvature(std::size_t element, double s) const { return fits_.at(element)(s); }

private:
    /// kappa*(s) = c0 + c1 u + c2 u^2, u = (s - centre) / scale.
    struct polynomial {
        double centre = 0, scale = 1;
        Eigen::Vector3d coefficients = Eigen::Vector3d::Zero();
        double operator()(double s) const {
            const double u = (s - centre) / scale;
            return coefficients(0) + u * (coefficients(1) + u * coefficients(2));
        }
    };

    /// Least-squares fit through samples [begin, end), of degree 2, or 1 with only two samples.
    polynomial fit(double centre, double scale, std::size_t begin, std::size_t end) {
        const Eigen::Index count = static_cast<Eigen::Index>(end - begin);
        const Eigen::Index terms = count >= 3 ? 3 : 2;
        vandermonde_.resize(count, terms);
        rhs_.resize(count);
        for (Eigen::Index r = 0; r < count; ++r) {
            const double u = (sample_s_[begin + static_cast<std::size_t>(r)] - centre) / scale;
            double power = 1;
            for (Eigen::Index c = 0; c < terms; ++c, power *= u) vandermonde_(r, c) = power;
            rhs_(r) = samples_[begin + static_cast<std::size_t>(r)];
        }
        polynomial p;
        p.centre = centre;
        p.scale = scale;
        p.coefficients.head(terms) = vandermonde_.colPivHouseholderQr().solve(rhs_);
        return p;
    }

    template <class Problem>
    static double bending_stiffness(const adaptation_context<Problem>& ctx, std::size_t i) {
        return ctx.problem.element(i).properties().bending_stiffness();
    }

    quadrature_rule<double> integration_;
    std::vector<double> samples_, sample_s_;
    std::vector<polynomial> fits_;
    Eigen::MatrixXd vandermonde_;
    Eigen::VectorXd rhs_;
};

}  // namespace aancf

// Shared fixtures of the mesh-change tests (state_transfer.test.cpp, marking.test.cpp): the paper's cable, a
// smooth random plane field with its exact slope, its nodal vector, and the fields a problem interpolates at a
// material coordinate, with their largest magnitudes over sample points (the scales of relative tolerances).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/ancf_cable.hpp"
#include "aancf/mesh/line_mesh.hpp"

namespace cable_fixtures {

using aancf::line_mesh;
using aancf::mesh_action;
using vec = Eigen::VectorXd;
using v2 = Eigen::Vector2d;
using default_element = aancf::ancf_cable_element<double>;
using default_problem = aancf::cable_problem<default_element>;

// The paper's cable (sect. 8): E = 2e9 Pa, rho = 7800 kg/m^3, d = 0.01 m, C = 0.1 s.
inline aancf::cable_properties<double> paper_properties() {
    return aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
}
inline const Eigen::Vector2d paper_gravity(0, -9.81);  // [m/s^2] (the problem's default is none)

/// A smooth random plane curve (or velocity field) r(s) = base + stretch s e_x + sum_k a_k sin(k s + p_k),
/// with its exact derivative, so nodal vectors are exact samples of a known C-infinity field.
struct smooth_field {
    v2 base = v2::Zero();
    double stretch = 0;
    std::array<v2, 3> amplitude{};
    std::array<v2, 3> phase{};

    smooth_field(std::mt19937& rng, double stretch_, double amplitude_scale, const v2& base_ = v2::Zero())
        : base(base_), stretch(stretch_) {
        std::uniform_real_distribution<double> u(-1, 1);
        for (int k = 0; k < 3; ++k) {
            amplitude[k] = amplitude_scale * v2(u(rng), u(rng)) / (k + 1);
            phase[k] = 3.0 * v2(u(rng), u(rng));
        }
    }
    v2 value(double s) const {
        v2 r = base + v2(stretch * s, 0);
        for (int k = 0; k < 3; ++k)
            for (int d = 0; d < 2; ++d) r(d) += amplitude[k](d) * std::sin((k + 1) * s + phase[k](d));
        return r;
    }
    v2 slope(double s) const {
        v2 r(stretch, 0);
        for (int k = 0; k < 3; ++k)
            for (int d = 0; d < 2; ++d) r(d) += amplitude[k](d) * (k + 1) * std::cos((k + 1) * s + phase[k](d));
        return r;
    }
};

template <class Mesh>
vec nodal_vector(const Mesh& mesh, const smooth_field& f) {
    vec q(4 * mesh.node_count());
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        q.segment<2>(4 * j) = f.value(mesh.node_at(j).s);
        q.segment<2>(4 * j + 2) = f.slope(mesh.node_at(j).s);
    }
    return q;
}

/// The fields a problem interpolates at material coordinate s.
struct field_sample {
    v2 r, r_x, r_dot, r_dd;
    double axial_strain, curvature;
};

template <class Problem>
field_sample sample(const Problem& p, const vec& q, const vec& q_dot, const vec& q_dd, double s) {
    const std::size_t i = p.mesh().element_containing(s);
    const double x = s - p.mesh().element_start(i);
    const auto& el = p.element(i);
    const Eigen::Matrix<double, 8, 1> e = q.segment<8>(4 * i);
    return {el.position(e, x),
            el.slope(e, x),
            el.position(q_dot.segment<8>(4 * i), x),
            el.position(q_dd.segment<8>(4 * i), x),
            el.axial_strain_at(e, x),
            el.curvature(e, x)};
}

/// `per_element` points strictly inside every element of the mesh.
template <class Mesh>
std::vector<double> sample_points(const Mesh& mesh, int per_element) {
    std::vector<double> s;
    for (std::size_t i = 0; i < mesh.element_count(); ++i)
        for (int k = 0; k < per_element; ++k)
            s.push_back(mesh.element_start(i) + mesh.element_length(i) * (k + 0.5) / per_element);
    return s;
}

/// The largest magnitude of each field over the sample points (the scales of relative tolerances).
struct field_scale {
    double r = 0, r_dot = 0, r_dd = 0, axial_strain = 0, curvature = 0;
};

template <class Problem>
field_scale field_scales(const Problem& p, const vec& q, const vec& q_dot, const vec& q_dd,
                         const std::vector<double>& points) {
    field_scale m;
    for (double s : points) {
        const auto f = sample(p, q, q_dot, q_dd, s);
        m.r = std::max(m.r, f.r.norm());
        m.r_dot = std::max(m.r_dot, f.r_dot.norm());
        m.r_dd = std::max(m.r_dd, f.r_dd.norm());
        m.axial_strain = std::max(m.axial_strain, std::abs(f.axial_strain));
        m.curvature = std::max(m.curvature, std::abs(f.curvature));
    }
    return m;
}

}  // namespace cable_fixtures

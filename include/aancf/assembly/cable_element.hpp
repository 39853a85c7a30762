#pragma once
/// @file cable_element.hpp
/// What cable_problem asks of its Element policy, checked at compile time (is_cable_element), as
/// ancf_cable_element provides it:
///   scalar_type, element_vector, element_matrix; a constructor Element(length, cable_properties<scalar_type>,
///       quadrature_orders);
///   mass_matrix() -> element_matrix, gravity_force(space_vector g) -> element_vector, optionally `dimension` (2 or 3;
///       2 if absent),
///   internal_forces(e, e_dot, element_vector& Q), internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Q,
///       element_matrix& A),
///   strain_energy(e), damping_power(e, e_dot), position/slope/curvature/axial_strain_at(e, x), bending_angle(e)
/// (e, e_dot: the element's nodal coordinates, 4 dimension entries; x in [0, length] its material coordinate),
/// and optionally internal_forces_and_symmetric_tangent (the upper triangle of the symmetric tangent only).
#include <Eigen/Core>
#include <type_traits>
#include <utility>

#include "aancf/element/ancf_cable.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

namespace detail {
/// Element::dimension, or 2 for an element that does not say.
template <class Element, class = void>
struct element_dimension : std::integral_constant<int, 2> {};
template <class Element>
struct element_dimension<Element, std::void_t<decltype(Element::dimension)>>
    : std::integral_constant<int, Element::dimension> {};

/// Whether the element has internal_forces_and_symmetric_tangent (the upper triangle of the symmetric
/// tangent only, for symmetric solvers); other elements are symmetrised from the combined tangent.
template <class Element, class = void>
struct has_symmetric_tangent : std::false_type {};
template <class Element>
struct has_symmetric_tangent<
    Element,
    std::void_t<decltype(std::declval<const Element&>().internal_forces_and_symmetric_tangent(
        std::declval<const typename Element::element_vector&>(),
        std::declval<const typename Element::element_vector&>(), typename Element::scalar_type(),
        typename Element::scalar_type(), std::declval<typename Element::element_vector&>(),
        std::declval<typename Element::element_matrix&>(), static_cast<typename Element::scalar_type*>(nullptr)))>>
    : std::true_type {};
template <class E, class = void>
struct is_cable_element : std::false_type {};
template <class E>
struct is_cable_element<
    E, std::void_t<
           typename E::scalar_type, typename E::element_vector, typename E::element_matrix,
           decltype(E(std::declval<typename E::scalar_type>(),
                      std::declval<const cable_properties<typename E::scalar_type>&>(),
                      std::declval<quadrature_orders>())),
           decltype(std::declval<typename E::element_matrix&>() = std::declval<const E&>().mass_matrix()),
           decltype(std::declval<typename E::element_vector&>() = std::declval<const E&>().gravity_force(
                        std::declval<Eigen::Matrix<typename E::scalar_type, element_dimension<E>::value, 1>>())),
           decltype(std::declval<const E&>().internal_forces(std::declval<const typename E::element_vector&>(),
                                                             std::declval<const typename E::element_vector&>(),
                                                             std::declval<typename E::element_vector&>())),
           decltype(std::declval<const E&>().internal_forces_and_combined_tangent(
               std::declval<const typename E::element_vector&>(), std::declval<const typename E::element_vector&>(),
               std::declval<typename E::scalar_type>(), std::declval<typename E::scalar_type>(),
               std::declval<typename E::element_vector&>(), std::declval<typename E::element_matrix&>())),
           decltype(std::declval<const E&>().strain_energy(std::declval<const typename E::element_vector&>())),
           decltype(std::declval<const E&>().damping_power(std::declval<const typename E::element_vector&>(),
                                                           std::declval<const typename E::element_vector&>())),
           decltype(std::declval<const E&>().position(std::declval<const typename E::element_vector&>(),
                                                      std::declval<typename E::scalar_type>())),
           decltype(std::declval<const E&>().slope(std::declval<const typename E::element_vector&>(),
                                                   std::declval<typename E::scalar_type>())),
           decltype(std::declval<const E&>().curvature(std::declval<const typename E::element_vector&>(),
                                                       std::declval<typename E::scalar_type>())),
           decltype(std::declval<const E&>().axial_strain_at(std::declval<const typename E::element_vector&>(),
                                                             std::declval<typename E::scalar_type>())),
           decltype(std::declval<const E&>().bending_angle(std::declval<const typename E::element_vector&>()))>>
    : std::true_type {};
}  // namespace detail

}  // namespace aancf

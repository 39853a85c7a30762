#pragma once
/// @file scenario.hpp
/// A scenario: a cable problem and its analysis as a file describes it (docs/SCENARIOS.md documents every key
/// with its unit, default and allowed values), checked completely by read_scenario (read_scenario.hpp) before
/// anything is computed or written, and made into the library's objects by scenario_problem.hpp. aancf-run is
/// a program over it; a host program or the Python package loads the same files with the same messages.
///
///     aancf::scenarios::scenario s = aancf::scenarios::read_scenario(text, "cantilever.toml");
///     s.analysis.type;     // "static" | "dynamic" | "modes"
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aancf/analysis/static_solver.hpp"
#include "aancf/model/cable_properties.hpp"
#include "aancf/model/constraints.hpp"
#include "aancf/model/time_function.hpp"
#include "aancf/options/mesh_options.hpp"

namespace aancf::scenarios {

/// A malformed scenario: the message is "<file>:<line>: <key> ..." (without the line if the key is absent), or
/// "<file>: ..." for a file that cannot be read. Programs exit with status 2 on it, before writing anything.
class scenario_error : public std::invalid_argument {
public:
    scenario_error(const std::string& file, std::string key, std::size_t line, const std::string& message)
        : std::invalid_argument(file + ":" + (line ? std::to_string(line) + ":" : std::string()) + " " + key + " " +
                                message),
          key_(std::move(key)),
          line_(line) {}
    /// The file itself is wrong ("<file>: <message>"): no key, no line.
    scenario_error(const std::string& file, const std::string& message)
        : std::invalid_argument(file + ": " + message), line_(0) {}
    const std::string& key() const { return key_; }
    std::size_t line() const { return line_; }

private:
    std::string key_;
    std::size_t line_;
};

/// Where a support or a point load acts: "start", "end" or a node index of the initial mesh.
struct node_reference {
    std::string where = "end";  ///< "start", "end" or the index as text (cable_problem::node_id_at takes it)
    std::size_t line = 0;
};

struct support_spec {
    node_reference at;
    std::string type;  ///< pinned | clamped | fixed | prescribed | slider | winch
    aancf::node_coordinate coordinate = aancf::node_coordinate::y;  ///< prescribed, slider (z, slope_z in 3D)
    aancf::time_function<double> motion;                            ///< prescribed: the coordinate moves by f(t)
    // winch (THEORY.md section 11.3): the node is held at its initial position, the exit
    aancf::time_function<double> rate;  ///< [m/s] unstretched cable paid out (negative: reeled in)
    double min_length = 0;              ///< [m] the model never holds less cable
    double element_length = 0;          ///< [m] the elements the winch makes (0: the element at it)
    /// A constant-tension winch (THEORY.md section 11.6): the tension [N] it holds up to max_rate [m/s] (rate unused)
    std::optional<aancf::time_function<double>> tension;
    double max_rate = 0;
    double tension_tolerance = 1e-6;  ///< the relative error of the tension at a step's end
    std::size_t line = 0;
};

struct load_spec {
    std::string type;                                     ///< point_force | point_mass | distributed
    node_reference at;                                    ///< point loads
    Eigen::Vector3d force = Eigen::Vector3d::Zero();      ///< point_force [N]: global (F_x, F_y[, F_z]) or (f_t, f_n)
    std::string frame = "dead";                           ///< point_force: dead | follower (planar only)
    double mass = 0;                                      ///< point_mass [kg]
    Eigen::Vector3d intensity = Eigen::Vector3d::Zero();  ///< distributed [N/m] per reference length
    double start = 0, end = std::numeric_limits<double>::infinity();  ///< distributed: s range [m]
    aancf::time_function<double> time;                                ///< the load is its vector times f(t)
    std::size_t line = 0;
};

/// The vectors of a scenario are 3-vectors; a planar one (cable.dim = 2) has z = 0 and uses head<2>().
struct cable_spec {
    int dim = 2;                                      ///< 2: the planar cable; 3: the spatial cable (docs/SPATIAL.md)
    double length = 0;                                ///< [m]
    int elements = 0;                                 ///< initial uniform mesh (or nodes)
    std::vector<double> nodes;                        ///< material coordinates of the initial mesh [m]
    Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< [m]
    Eigen::Vector3d direction{1, 0, 0};               ///< unit
    double stretch = 0;                               ///< |r_x| - 1 of the initial configuration [-]
    aancf::cable_properties<double> properties;
    std::string axial_strain = "engineering";  ///< engineering | green
    std::string curvature = "material";        ///< material | geometric
    int axial_points = 5, bending_points = 3;
    Eigen::Vector3d initial_velocity = Eigen::Vector3d::Zero();  ///< [m/s], uniform
    std::vector<std::array<double, 4>> velocity_table;           ///< rows [s, v_x, v_y, v_z (0 in 2D)], or empty
    // in water and on the seabed (THEORY.md section 10)
    double section_diameter = 0;             ///< the section's d [m] (cable.d), 0 if the section is given otherwise
    double diameter_hydro = 0;               ///< d_h [m]: cable.diameter_hydro, else the section's d (0: none)
    double drag_normal = 0, drag_axial = 0;  ///< C_dn (on d_h), C_dt (on pi d_h) [-]
    double added_mass_normal = 0, added_mass_axial = 0;  ///< C_an, C_at [-]
    std::string initial_shape = "straight";              ///< straight | catenary (from start to `to`) | rows
    Eigen::Vector3d to = Eigen::Vector3d::Zero();        ///< catenary: the end point [m]
    std::vector<std::array<double, 4>> shape_rows;       ///< rows: [s, x, y, z (0 in 2D)] of the spline [m]

    std::size_t node_count() const { return nodes.empty() ? std::size_t(elements) + 1 : nodes.size(); }
};

struct analysis_spec {
    std::string type;               ///< static | dynamic | modes
    aancf::static_options statics;  ///< static (and start_from_static, about = "static")
    // dynamic
    double t_end = 0, dt = 0, alpha = -0.1, output_every = 0;
    std::string newton = "modified";
    /// The error-controlled step (aancf/integrator/step_control.hpp): the position error a second of simulated time
    /// may accumulate from the steps [m/s] (0: fixed steps of dt; with it, dt is the first step), the smallest
    /// (0: 1e-10 s) and the largest step [s].
    double time_tolerance = 0, dt_min = 0, dt_max = std::numeric_limits<double>::infinity();
    bool start_from_static = false;
    // modes
    int count = 3;
    std::string about = "reference";  ///< reference | static
};

/// [water]: the fluid around the cable (THEORY.md section 10.1).
struct water_spec {
    bool given = false;
    double density = 1025;                              ///< rho_w [kg/m^3]
    double surface = 0;                                 ///< the free surface's height [m]
    Eigen::Vector3d current = Eigen::Vector3d::Zero();  ///< uniform U [m/s]
    std::vector<std::array<double, 4>> current_table;   ///< rows [height, u_x, u_y(, u_z)], or empty
    std::size_t line = 0;
};

/// [seabed]: a flat bed with penalty contact and regularised Coulomb friction (THEORY.md section 10.4).
struct seabed_spec {
    bool given = false;
    double height = 0;                                ///< h_b [m]
    double stiffness = 0;                             ///< k [Pa/m]
    double damping = 0;                               ///< c [Pa s/m]
    double friction_axial = 0, friction_lateral = 0;  ///< mu_a, mu_l [-]
    double friction_velocity = 0.01;                  ///< v_s [m/s]
    std::size_t line = 0;
};

/// [[obstacle]]: a rigid circle (in the plane) or cylinder (in space) the cable wraps over, with penalty contact
/// and regularised Coulomb friction against its surface's own velocity (THEORY.md section 11).
struct obstacle_spec {
    std::string type;  ///< circle (cable.dim = 2) | cylinder (cable.dim = 3)
    /// The centre's coordinates x(t), y(t)(, z(t)) [m] (constants for center = [x, y]); the third unused in 2D.
    std::array<aancf::time_function<double>, 3> center{aancf::time_function<double>::constant(0),
                                                       aancf::time_function<double>::constant(0),
                                                       aancf::time_function<double>::constant(0)};
    double radius = 0;                               ///< R [m]
    double stiffness = 0;                            ///< k [Pa/m]
    double damping = 0;                              ///< c [Pa s/m]
    double friction = 0;                             ///< mu [-]
    double friction_velocity = 1e-3;                 ///< v_s [m/s]
    aancf::time_function<double> angular_velocity =  ///< omega(t) [rad/s], about +z (in space: about `axis`)
        aancf::time_function<double>::constant(0);
    Eigen::Vector3d axis{0, 0, 1};  ///< cylinder: its axis, unit
    std::size_t line = 0;
};

struct output_spec {
    double vtk_every = 0;           ///< [s], 0: none
    std::vector<double> snapshots;  ///< [s]
    std::vector<double> probes;     ///< [m]
    std::vector<double> sensors;    ///< [m] sensors.csv
    int envelope = 0;               ///< envelope.csv: points along s (0: none)
    int samples = 16;               ///< configuration.csv, modes.csv: points per element (ends included)
};

/// The whole scenario, checked.
struct scenario {
    std::string file;  ///< as given, for messages
    cable_spec cable;
    Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
    std::vector<support_spec> supports;
    std::vector<load_spec> loads;
    water_spec water;
    seabed_spec seabed;
    std::vector<obstacle_spec> obstacles;  ///< in file order (history.csv's wrap_angle_<k>, k = 1, 2, ...)
    analysis_spec analysis;
    bool adaptive = false;              ///< an [adaptivity] table was given
    int max_cycles = 10;                ///< adaptive statics: most solves
    aancf::options::mesh_options mesh;  ///< its options (mesh = "adaptive"), or uniform
    std::size_t adaptivity_line = 0;
    output_spec output;

    /// The reference configuration's position of s (unstretched, straight) [m], a Dim-vector (cable.dim).
    template <int Dim = 2>
    Eigen::Matrix<double, Dim, 1> reference_position(double s) const {
        return (cable.start + s * cable.direction).template head<Dim>();
    }
};

}  // namespace aancf::scenarios

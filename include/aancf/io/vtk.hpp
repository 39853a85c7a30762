#pragma once
/// @file vtk.hpp
/// ParaView output of a cable: its centre line at one time as a VTK PolyData file (.vtp, ASCII XML),
/// with the element nodes as vertices, and a collection (.pvd) that lists the files by time, so ParaView
/// plays them as an animation.
///
///     aancf::vtk_collection movie("out/vtk", "cable");
///     movie.write(t, aancf::sample_centre_line(cable, q, 16));   // out/vtk/cable_0000.vtp, ...
///     movie.close();                                              // out/vtk/cable.pvd (also written on the way)
#include <Eigen/Core>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aancf {

/// The centre line sampled along the cable: points (x, y, z), their material coordinate s and curvature, and
/// which samples are element nodes. A planar cable leaves z empty (z = 0 in the files).
struct centre_line {
    std::vector<double> x, y, z, s, curvature;
    std::vector<std::size_t> nodes;  ///< sample indices that are element nodes
};

/// The curvature as one number for outputs [1/m]: the signed curvature of a planar cable, the length
/// |kappa| of the curvature vector of a spatial one.
inline double curvature_scalar(double kappa) { return kappa; }
template <class Derived>
double curvature_scalar(const Eigen::MatrixBase<Derived>& kappa) {
    return kappa.norm();
}

/// Samples every element at `samples_per_element` points (both ends included; shared nodes once), in the
/// plane or in space.
template <class Problem, class Vector>
centre_line sample_centre_line(const Problem& problem, const Vector& q, int samples_per_element) {
    if (samples_per_element < 2)
        throw std::invalid_argument("sample_centre_line: samples_per_element must be >= 2, got " +
                                    std::to_string(samples_per_element));
    centre_line line;
    const auto& mesh = problem.mesh();
    for (std::size_t i = 0; i < mesh.element_count(); ++i) {
        const auto& element = problem.element(i);
        const auto e = q.template segment<Problem::element_dofs>(static_cast<Eigen::Index>(Problem::node_dofs * i));
        for (int k = i == 0 ? 0 : 1; k < samples_per_element; ++k) {
            const double x = element.length() * k / (samples_per_element - 1);
            if (k == 0 || k == samples_per_element - 1) line.nodes.push_back(line.x.size());
            const auto r = element.position(e, x);
            line.x.push_back(r(0));
            line.y.push_back(r(1));
            if constexpr (Problem::dim == 3) line.z.push_back(r(2));
            line.s.push_back(mesh.element_start(i) + x);
            line.curvature.push_back(curvature_scalar(element.curvature(e, x)));
        }
    }
    return line;
}

/// Writes one .vtp file: the polyline through all samples, a vertex at every element node, and the point
/// data s [m] and curvature [1/m] (curvature_scalar).
inline void write_vtp(const std::filesystem::path& path, const centre_line& line) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("write_vtp: cannot write " + path.string());
    out << std::setprecision(12);
    const std::size_t n = line.x.size();
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<PolyData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << line.nodes.size()
        << "\" NumberOfLines=\"1\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    out << "<PointData Scalars=\"curvature\">\n<DataArray type=\"Float64\" Name=\"s\" format=\"ascii\">\n";
    for (double v : line.s) out << v << '\n';
    out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"curvature\" format=\"ascii\">\n";
    for (double v : line.curvature) out << v << '\n';
    out << "</DataArray>\n</PointData>\n";
    out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < n; ++k) {
        out << line.x[k] << ' ' << line.y[k] << ' ';
        if (k < line.z.size())
            out << line.z[k] << '\n';
        else
            out << "0\n";
    }
    out << "</DataArray>\n</Points>\n";
    out << "<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t k : line.nodes) out << k << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 1; k <= line.nodes.size(); ++k) out << k << '\n';
    out << "</DataArray>\n</Verts>\n";
    out << "<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < n; ++k) out << k << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n"
        << n << "\n</DataArray>\n</Lines>\n";
    out << "</Piece>\n</PolyData>\n</VTKFile>\n";
    out.close();  // the last buffered bytes are written here: check them too
    if (!out) throw std::runtime_error("write_vtp: writing " + path.string() + " failed: " + std::strerror(errno));
}

/// A time series of .vtp files in one folder with its .pvd index, rewritten after every file so that a run
/// that stops early still leaves a readable collection.
class vtk_collection {
public:
    vtk_collection(std::filesystem::path folder, std::string name)
        : folder_(std::move(folder)), name_(std::move(name)) {
        std::filesystem::create_directories(folder_);
    }

    /// Writes <name>_NNNN.vtp for time t [s] and updates <name>.pvd.
    void write(double t, const centre_line& line) {
        std::ostringstream file;
        file << name_ << '_' << std::setw(4) << std::setfill('0') << entries_.size() << ".vtp";
        write_vtp(folder_ / file.str(), line);
        entries_.push_back({t, file.str()});
        close();
    }

    /// Writes the .pvd index of the files so far.
    void close() const {
        std::ofstream out(folder_ / (name_ + ".pvd"));
        if (!out) throw std::runtime_error("vtk_collection: cannot write " + (folder_ / (name_ + ".pvd")).string());
        out << std::setprecision(12)
            << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
        for (const auto& entry : entries_)
            out << "<DataSet timestep=\"" << entry.t << "\" part=\"0\" file=\"" << entry.file << "\"/>\n";
        out << "</Collection>\n</VTKFile>\n";
        out.close();
        if (!out)
            throw std::runtime_error("vtk_collection: writing " + (folder_ / (name_ + ".pvd")).string() +
                                     " failed: " + std::strerror(errno));
    }

    /// One frame of the collection: its time [s] and file name (in the folder).
    struct entry {
        double t;
        std::string file;
    };
    const std::vector<entry>& entries() const { return entries_; }
    /// Continues a collection whose frames `entries` are in the folder already (a restart from a checkpoint,
    /// docs/CHECKPOINT.md): rewrites the .pvd index of them; the next write() numbers on.
    void resume(std::vector<entry> entries) {
        entries_ = std::move(entries);
        close();
    }

private:
    std::filesystem::path folder_;
    std::string name_;
    std::vector<entry> entries_;
};

}  // namespace aancf

// Links aancf::cholmod from the installed package: starts CHOLMOD and solves a
// 3x3 SPD system with Eigen's CholmodSupernodalLLT. Exits 1 on any failure.
#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <cholmod.h>

#include <iostream>
#include <vector>

int main() {
    cholmod_common common;
    if (!cholmod_start(&common)) return 1;
    cholmod_finish(&common);

    // A = [4 1 0; 1 3 1; 0 1 2], x_true = (1, 2, 3), b = A x_true.
    std::vector<Eigen::Triplet<double>> entries{{0, 0, 4.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, 3.0},
                                                {1, 2, 1.0}, {2, 1, 1.0}, {2, 2, 2.0}};
    Eigen::SparseMatrix<double> a(3, 3);
    a.setFromTriplets(entries.begin(), entries.end());
    const Eigen::Vector3d x_true(1.0, 2.0, 3.0);
    const Eigen::VectorXd b = a * x_true;

    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver;
    solver.compute(a);
    if (solver.info() != Eigen::Success) return 1;
    const Eigen::VectorXd x = solver.solve(b);
    const double error = (x - x_true).norm();
    std::cout << "CHOLMOD " << CHOLMOD_MAIN_VERSION << '.' << CHOLMOD_SUB_VERSION << '.' << CHOLMOD_SUBSUB_VERSION
              << " supernodal LLT error " << error << '\n';
    return error < 1e-12 ? 0 : 1;
}

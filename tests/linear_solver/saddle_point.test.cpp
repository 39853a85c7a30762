// Tests of the saddle-point solver policies (include/aancf/linear_solver/, THEORY.md section 3.5) on
// systems [A G^T; G 0][x; y] = [f; g] with a known dense solution: a chain of random symmetric positive
// definite 8 x 8 element blocks (A block tridiagonal in 4 x 4 node blocks, like the cable's iteration
// matrix) with supports of the cable's kinds and, for the chain solver's fallback, a constraint coupling
// distant nodes. The chain solver must match the dense solve to round-off, read only the upper triangle,
// refuse what is not a chain, and report what it cannot factorise.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cmath>
#include <random>
#include <tuple>
#include <stdexcept>
#include <vector>

#include "aancf/linear_solver/chain.hpp"
#include "aancf/linear_solver/cholmod.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/diagnostics.hpp"
#include "aancf/linear_solver/saddle_point.hpp"

namespace {

using sparse = Eigen::SparseMatrix<double>;

/// A chain of `elements` random SPD 8 x 8 blocks plus a diagonal (mass-like) term; the scales of the
/// position and slope rows differ by `slope_scale`^2 (like rho A L vs rho A L^3), so the diagonal scaling
/// of the chain solver is exercised.
Eigen::MatrixXd random_chain(int elements, unsigned seed, double slope_scale = 1.0) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(-1, 1);
    const int n = 4 * (elements + 1);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int e = 0; e < elements; ++e) {
        Eigen::MatrixXd B(8, 8);
        for (int i = 0; i < 8; ++i)
            for (int j = 0; j < 8; ++j) B(i, j) = uniform(random);
        A.block(4 * e, 4 * e, 8, 8) += B * B.transpose() / 8;
    }
    A.diagonal().array() += 0.05;
    Eigen::VectorXd scale(n);
    for (int i = 0; i < n; ++i) scale(i) = (i % 4) < 2 ? 1.0 : slope_scale;
    return scale.asDiagonal() * A * scale.asDiagonal();
}

/// The upper triangle of a dense symmetric matrix, as the problem fills it for symmetric solvers.
sparse upper(const Eigen::MatrixXd& A) {
    const Eigen::MatrixXd triangle = A.triangularView<Eigen::Upper>();
    return triangle.sparseView();
}

/// Dense solution of [A G^T; G 0][x; y] = [f; g].
void dense_solution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::VectorXd& f,
                    const Eigen::VectorXd& g, Eigen::VectorXd& x, Eigen::VectorXd& y) {
    const Eigen::Index n = A.rows(), m = G.rows();
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = A;
    K.topRightCorner(n, m) = G.transpose();
    K.bottomLeftCorner(m, n) = G;
    Eigen::VectorXd rhs(n + m);
    rhs << f, g;
    const Eigen::VectorXd solution = K.fullPivLu().solve(rhs);
    x = solution.head(n);
    y = solution.tail(m);
}

/// Supports of the cable's kinds: a clamp at node 0 (3 rows: position, slope direction (cos 0.3, sin 0.3)),
/// a pin at node 3, a slider (one coordinate) at the last node, and optionally a row coupling nodes 1 and
/// `far` (a user constraint between distant nodes).
Eigen::MatrixXd supports(int nodes, int far = -1) {
    const int rows = 6 + (far >= 0 ? 1 : 0);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(rows, 4 * nodes);
    G(0, 0) = G(1, 1) = 1;
    G(2, 2) = -std::sin(0.3);
    G(2, 3) = std::cos(0.3);
    G(3, 12) = G(4, 13) = 1;
    G(5, 4 * nodes - 3) = 1;
    if (far >= 0) {
        G(6, 4) = 1;
        G(6, 4 * far + 1) = -0.5;
    }
    return G;
}

template <class Solver>
void check_against_dense(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, double tolerance) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(-1, 1);
    Eigen::VectorXd f(A.rows()), g(G.rows());
    for (Eigen::Index i = 0; i < f.size(); ++i) f(i) = uniform(random);
    for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = uniform(random);
    Eigen::VectorXd x_expected, y_expected, x, y;
    dense_solution(A, G, f, g, x_expected, y_expected);
    const sparse A_sparse = Solver::symmetric ? upper(A) : sparse(A.sparseView());
    const sparse G_sparse = G.sparseView();
    Solver solver;
    solver.analyzePattern(A_sparse, G_sparse);
    solver.factorize(A_sparse, G_sparse);
    REQUIRE(solver.info() == Eigen::Success);
    solver.solve(G_sparse, f, g, x, y);
    const double scale = std::max(x_expected.lpNorm<Eigen::Infinity>(), y_expected.lpNorm<Eigen::Infinity>());
    CAPTURE(Solver::name, scale);
    CHECK((x - x_expected).lpNorm<Eigen::Infinity>() <= tolerance * scale);
    CHECK((y - y_expected).lpNorm<Eigen::Infinity>() <= tolerance * scale);
    // a second factorisation with other values in the same pattern (the Newton loop's use)
    const Eigen::MatrixXd A2 = A + Eigen::MatrixXd(Eigen::VectorXd::LinSpaced(A.rows(), 0.1, 0.3).asDiagonal());
    const sparse A2_sparse = Solver::symmetric ? upper(A2) : sparse(A2.sparseView());
    solver.factorize(A2_sparse, G_sparse);
    REQUIRE(solver.info() == Eigen::Success);
    solver.solve(G_sparse, f, g, x, y);
    dense_solution(A2, G, f, g, x_expected, y_expected);
    CHECK((x - x_expected).lpNorm<Eigen::Infinity>() <= tolerance * scale);
    CHECK((y - y_expected).lpNorm<Eigen::Infinity>() <= tolerance * scale);
}

}  // namespace

TEST_CASE("every saddle-point policy solves a supported chain like a dense solve", "[linear_solver]") {
    // 12 elements, condition of A ~1e3 (random blocks plus 0.05 I) and of the slope rows scaled by
    // 1e-2: every policy is backward stable, so 1e-10 of the solution's size is round-off (eps times the
    // condition of the saddle-point matrix, ~1e6) with margin.
    const double slope_scale = GENERATE(1.0, 1e-2);
    CAPTURE(slope_scale);
    const Eigen::MatrixXd A = random_chain(12, 1, slope_scale), G = supports(13);
    check_against_dense<aancf::chain_solver>(A, G, 1e-10);
    check_against_dense<aancf::eigen_schur_solver>(A, G, 1e-10);
    check_against_dense<aancf::cholmod_schur_solver>(A, G, 1e-10);
    check_against_dense<aancf::eigen_ldlt_saddle_solver>(A, G, 1e-10);
    check_against_dense<aancf::eigen_lu_saddle_solver>(A, G, 1e-10);
}

/// random_chain with a non-symmetric part in every element block: B C^T with B, C random 8 x 8 (scaled by
/// `skew` against the symmetric part, as a friction's or an objective damping's tangent is against the cable's).
Eigen::MatrixXd random_nonsymmetric_chain(int elements, unsigned seed, double skew, double slope_scale = 1.0) {
    Eigen::MatrixXd A = random_chain(elements, seed, slope_scale);
    std::mt19937 random(seed + 1000);
    std::uniform_real_distribution<double> uniform(-1, 1);
    Eigen::VectorXd scale(A.rows());
    for (Eigen::Index i = 0; i < scale.size(); ++i) scale(i) = (i % 4) < 2 ? 1.0 : slope_scale;
    for (int e = 0; e < elements; ++e) {
        Eigen::MatrixXd B(8, 8), C(8, 8);
        for (int i = 0; i < 8; ++i)
            for (int j = 0; j < 8; ++j) B(i, j) = uniform(random), C(i, j) = uniform(random);
        A.block(4 * e, 4 * e, 8, 8) += skew * scale.segment(4 * e, 8).asDiagonal() * (B * C.transpose() / 8) *
                                       scale.segment(4 * e, 8).asDiagonal();
    }
    return A;
}

TEST_CASE("the non-symmetric chain solver solves a non-symmetric supported chain like a dense solve",
          "[linear_solver][chain]") {
    // The block LU variant (chain_lu_solver) on chains whose element blocks have a non-symmetric part of 0.3 of
    // the symmetric one's size: every length from 1 to 9 nodes (both halves of the twisted elimination, the
    // meeting node at either end), the cable's supports with the slope rows scaled by 1e-2, a row coupling
    // distant nodes; round-off as in the first test case (LU with partial pivoting in each node block is backward
    // stable here: the scaled pivot blocks stay near the identity). And on a symmetric chain it gives the
    // Cholesky variant's solution to round-off.
    const double slope_scale = GENERATE(1.0, 1e-2);
    CAPTURE(slope_scale);
    check_against_dense<aancf::chain_lu_solver>(random_nonsymmetric_chain(12, 21, 0.3, slope_scale), supports(13),
                                                1e-10);
    check_against_dense<aancf::chain_lu_solver>(random_nonsymmetric_chain(12, 22, 0.3, slope_scale), supports(13, 9),
                                                1e-10);
    for (int nodes = 1; nodes <= 9; ++nodes) {
        CAPTURE(nodes);
        const Eigen::MatrixXd A = nodes > 1
                                      ? random_nonsymmetric_chain(nodes - 1, 30 + static_cast<unsigned>(nodes), 0.3)
                                      : Eigen::MatrixXd(Eigen::Matrix4d::Identity() * 2);
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nodes > 1 ? 4 : 2, 4 * nodes);
        G(0, 0) = G(1, 1) = 1;
        if (nodes > 1) G(2, 4 * nodes - 4) = G(3, 4 * nodes - 3) = 1;
        check_against_dense<aancf::chain_lu_solver>(A, G, 1e-10);
    }
    const Eigen::MatrixXd A = random_chain(12, 1, slope_scale), G = supports(13);
    const sparse G_sparse = G.sparseView();
    Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(A.rows(), -1, 1), g = Eigen::VectorXd::Constant(G.rows(), 0.1);
    Eigen::VectorXd x_lu, y_lu, x_cholesky, y_cholesky;
    aancf::chain_lu_solver lu;
    lu.analyzePattern(sparse(A.sparseView()), G_sparse);
    lu.factorize(sparse(A.sparseView()), G_sparse);
    lu.solve(G_sparse, f, g, x_lu, y_lu);
    aancf::chain_solver cholesky;
    cholesky.analyzePattern(upper(A), G_sparse);
    cholesky.factorize(upper(A), G_sparse);
    cholesky.solve(G_sparse, f, g, x_cholesky, y_cholesky);
    CHECK((x_lu - x_cholesky).lpNorm<Eigen::Infinity>() <= 1e-10 * x_cholesky.lpNorm<Eigen::Infinity>());
    CHECK((y_lu - y_cholesky).lpNorm<Eigen::Infinity>() <= 1e-10 * y_cholesky.lpNorm<Eigen::Infinity>());
    // pivot blocks that need row exchanges: each node's block plus a skew-symmetric part three times its largest
    // diagonal entry, so that in the first node's block, scaled to a unit diagonal, an entry below the diagonal
    // outweighs the diagonal's 1 (partial pivoting swaps rows there); round-off grows with the blocks' condition,
    // hence 1e-9
    Eigen::MatrixXd skewed = random_nonsymmetric_chain(8, 50, 0.3);
    std::mt19937 random(51);
    std::uniform_real_distribution<double> uniform(-1, 1);
    for (int j = 0; j < 9; ++j) {
        const Eigen::Matrix4d r = Eigen::Matrix4d::NullaryExpr([&]() { return uniform(random); });
        skewed.block<4, 4>(4 * j, 4 * j) +=
            3 * skewed.block<4, 4>(4 * j, 4 * j).diagonal().maxCoeff() * (r - r.transpose());
    }
    const Eigen::Matrix4d first = skewed.topLeftCorner<4, 4>();
    const Eigen::Vector4d unit = first.diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::Matrix4d scaled = unit.asDiagonal() * first * unit.asDiagonal();
    REQUIRE(scaled.triangularView<Eigen::StrictlyLower>().toDenseMatrix().cwiseAbs().maxCoeff() > 1);
    check_against_dense<aancf::chain_lu_solver>(skewed, supports(9), 1e-9);
    // a singular matrix is reported: two equal rows of the meeting node (9 nodes, m = 4), so that the last pivot
    // block is singular whatever the elimination before it
    Eigen::MatrixXd singular = random_nonsymmetric_chain(8, 40, 0.3);
    singular.row(4 * 4 + 2) = singular.row(4 * 4 + 1);
    const sparse none = Eigen::MatrixXd::Zero(0, singular.cols()).sparseView();
    aancf::chain_lu_solver solver;
    solver.analyzePattern(sparse(singular.sparseView()), none);
    solver.factorize(sparse(singular.sparseView()), none);
    CHECK(solver.info() == Eigen::NumericalIssue);
}

TEST_CASE("the chain solver keeps a row coupling distant nodes as a Schur complement", "[linear_solver][chain]") {
    // The supports plus a user row coupling nodes 1 and 9 (the documented fallback): still exact.
    const Eigen::MatrixXd A = random_chain(12, 2), G = supports(13, 9);
    check_against_dense<aancf::chain_solver>(A, G, 1e-10);
    aancf::chain_solver solver;
    solver.analyzePattern(upper(A), sparse(G.sparseView()));
    CHECK(solver.coupling_rows() == 1);
}

TEST_CASE("the twisted chain factorisation solves chains of every length and finds a bad pivot anywhere",
          "[linear_solver][chain]") {
    // The chain is eliminated from both ends towards the meeting node (n - 1) / 2: every length from 1 to 9
    // nodes (the meeting node at either end, an empty half, halves of equal and unequal length), pinned at
    // node 0 and at the last node, against the dense solve (round-off as in the first test case). Then, on 9
    // nodes (m = 4) and without supports, a node block with a positive diagonal that is indefinite in the
    // top half, at the meeting node and in the bottom half is reported, and so is a meeting node whose block
    // is positive definite but not what is left of it once both halves are eliminated.
    for (int nodes = 1; nodes <= 9; ++nodes) {
        CAPTURE(nodes);
        const Eigen::MatrixXd A = nodes > 1 ? random_chain(nodes - 1, 5 + static_cast<unsigned>(nodes))
                                            : Eigen::MatrixXd(Eigen::Matrix4d::Identity() * 2);
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nodes > 1 ? 4 : 2, 4 * nodes);
        G(0, 0) = G(1, 1) = 1;
        if (nodes > 1) G(2, 4 * nodes - 4) = G(3, 4 * nodes - 3) = 1;
        check_against_dense<aancf::chain_solver>(A, G, 1e-10);
    }
    const Eigen::MatrixXd A = random_chain(8, 11);
    const Eigen::MatrixXd G = Eigen::MatrixXd::Zero(0, A.cols());
    for (int node : {1, 4, 7}) {
        CAPTURE(node);
        Eigen::MatrixXd indefinite = A;
        const int i = 4 * node + 2;
        indefinite(i, i + 1) = indefinite(i + 1, i) = 3 * std::sqrt(A(i, i) * A(i + 1, i + 1));
        aancf::chain_solver solver;
        solver.analyzePattern(upper(indefinite), sparse(G.sparseView()));
        solver.factorize(upper(indefinite), sparse(G.sparseView()));
        CHECK(solver.info() == Eigen::NumericalIssue);
    }
    // the meeting node's own block positive, but not what is left of it after both halves are eliminated:
    // A_44 := (its Schur complements from both sides) + a little less than what they subtract
    Eigen::MatrixXd chain = A;
    const Eigen::MatrixXd top = A.topLeftCorner(16, 16), bottom = A.bottomRightCorner(16, 16);
    const Eigen::MatrixXd from_top =
        A.block(16, 12, 4, 4) * top.ldlt().solve(Eigen::MatrixXd(A.block(0, 16, 16, 4))).bottomRows(4);
    const Eigen::MatrixXd from_bottom =
        A.block(16, 20, 4, 4) * bottom.ldlt().solve(Eigen::MatrixXd(A.block(20, 16, 16, 4))).topRows(4);
    chain.block(16, 16, 4, 4) = from_top + from_bottom - 1e-3 * Eigen::Matrix4d::Identity();
    REQUIRE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(chain.block<4, 4>(16, 16)).eigenvalues().minCoeff() > 0);
    REQUIRE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(chain).eigenvalues().minCoeff() < 0);
    aancf::chain_solver solver;
    solver.analyzePattern(upper(chain), sparse(G.sparseView()));
    solver.factorize(upper(chain), sparse(G.sparseView()));
    CHECK(solver.info() == Eigen::NumericalIssue);
}

TEST_CASE("the chain solver reads only the upper triangle", "[linear_solver][chain]") {
    // The same matrix given in full, and with garbage in the chain's strictly lower triangle: the same solution.
    const Eigen::MatrixXd A = random_chain(6, 3), G = supports(7);
    Eigen::MatrixXd garbage = A;
    for (Eigen::Index c = 0; c < A.cols(); ++c)
        for (Eigen::Index r = c + 1; r < A.rows() && r / 4 <= c / 4 + 1; ++r) garbage(r, c) = 1e3;
    const sparse G_sparse = G.sparseView();
    const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(A.rows(), -1, 1), g = Eigen::VectorXd::Ones(G.rows());
    Eigen::VectorXd x1, y1, x2, y2;
    for (auto [matrix, x, y] :
         {std::tuple<const Eigen::MatrixXd*, Eigen::VectorXd*, Eigen::VectorXd*>{&A, &x1, &y1}, {&garbage, &x2, &y2}}) {
        const sparse full = matrix->sparseView();
        aancf::chain_solver solver;
        solver.analyzePattern(full, G_sparse);
        solver.factorize(full, G_sparse);
        REQUIRE(solver.info() == Eigen::Success);
        solver.solve(G_sparse, f, g, *x, *y);
    }
    CHECK(x1 == x2);  // bit for bit: the lower triangle is never read
    CHECK(y1 == y2);
}

TEST_CASE("the chain solver refuses a matrix that is not a chain and reports what it cannot factorise",
          "[linear_solver][chain][errors]") {
    const Eigen::MatrixXd A = random_chain(6, 4), G = supports(7);
    const sparse G_sparse = G.sparseView();
    aancf::chain_solver solver;
    SECTION("an entry coupling nodes 0 and 2") {
        Eigen::MatrixXd far = A;
        far(1, 9) = far(9, 1) = 0.01;
        REQUIRE_THROWS_AS(solver.analyzePattern(upper(far), G_sparse), std::invalid_argument);
        REQUIRE_THROWS_WITH(solver.analyzePattern(upper(far), G_sparse), Catch::Contains("not a chain"));
    }
    SECTION("a size that is not a multiple of 4") {
        const Eigen::MatrixXd odd = A.topLeftCorner(27, 27);
        REQUIRE_THROWS_AS(solver.analyzePattern(upper(odd), sparse(G.leftCols(27).sparseView())),
                          std::invalid_argument);
    }
    SECTION("an indefinite matrix") {
        // A negative direction at node 4 that no support removes
        Eigen::MatrixXd indefinite = A;
        indefinite(17, 17) = -1;
        solver.analyzePattern(upper(indefinite), G_sparse);
        solver.factorize(upper(indefinite), G_sparse);
        CHECK(solver.info() == Eigen::NumericalIssue);
    }
    SECTION("an indefinite direction that a support removes is no problem") {
        // The clamp fixes node 0's slope direction (-sin 0.3, cos 0.3): make A negative exactly along it
        Eigen::MatrixXd negative = A;
        Eigen::Vector4d direction(0, 0, -std::sin(0.3), std::cos(0.3));
        negative.topLeftCorner(4, 4) -= 10 * direction * direction.transpose();
        check_against_dense<aancf::chain_solver>(negative, G, 1e-10);
    }
    SECTION("dependent support rows at one node") {
        Eigen::MatrixXd twice = Eigen::MatrixXd::Zero(2, A.cols());
        twice(0, 0) = 1;
        twice(1, 0) = 2;
        solver.analyzePattern(upper(A), sparse(twice.sparseView()));
        solver.factorize(upper(A), sparse(twice.sparseView()));
        CHECK(solver.info() == Eigen::NumericalIssue);
    }
}

TEST_CASE("the Schur solver augments A where the constraints remove its indefinite directions",
          "[integrator][linear_solver]") {
    // A is indefinite only along DOF 2, which the constraint fixes (like a clamped root's slope DOF, whose tiny
    // mass can lose against a negative geometric stiffness): A + w G^T G is positive definite, Cholesky works
    // and the solution is the saddle point's. The second constraint couples DOFs 0 and 1, inside the pattern.
    Eigen::MatrixXd A_dense(4, 4);
    A_dense << 4, 1, 0, 0,  //
        1, 3, 0, 0,         //
        0, 0, -0.5, 0.2,    //
        0, 0, 0.2, 2;
    Eigen::MatrixXd G_dense(2, 4);
    G_dense << 0, 0, 1, 0,  //
        1, -1, 0, 0;
    const Eigen::SparseMatrix<double> A = A_dense.sparseView(), G = G_dense.sparseView();
    const Eigen::Vector4d f(1, -2, 3, 0.5);
    const Eigen::Vector2d g(0.25, -1);
    Eigen::VectorXd x_expected, y_expected, x, y;
    dense_solution(A_dense, G_dense, f, g, x_expected, y_expected);

    aancf::eigen_schur_solver solver;
    solver.analyzePattern(A, G);
    solver.factorize(A, G);
    REQUIRE(solver.info() == Eigen::Success);
    CHECK(solver.augmented());
    CHECK(solver.fallbacks() == 0);  // Cholesky of the augmented block succeeded
    CHECK_FALSE(solver.using_fallback());
    solver.solve(G, f, g, x, y);
    // a 4 x 4 system with condition ~10: agreement to 1e-13 is round-off
    CHECK((x - x_expected).lpNorm<Eigen::Infinity>() < 1e-13);
    CHECK((y - y_expected).lpNorm<Eigen::Infinity>() < 1e-13);

    // A constraint coupling DOFs 0 and 3, whose G^T G leaves A's pattern: no augmentation; the indefinite
    // block then falls back to SparseLU (once per pattern) and the solution is still the saddle point's.
    Eigen::MatrixXd G_far(2, 4);
    G_far << 0, 0, 1, 0,  //
        1, 0, 0, -1;
    const Eigen::SparseMatrix<double> G2 = G_far.sparseView();
    dense_solution(A_dense, G_far, f, g, x_expected, y_expected);
    std::vector<aancf::diagnostic> said;
    aancf::eigen_schur_solver plain;
    {
        aancf::scoped_diagnostic_sink capture([&](const aancf::diagnostic& d) { said.push_back(d); });
        plain.analyzePattern(A, G2);
        plain.factorize(A, G2);
        plain.factorize(A, G2);  // the fallback is said once, not at every factorisation
    }
    REQUIRE(plain.info() == Eigen::Success);
    CHECK_FALSE(plain.augmented());
    CHECK(plain.fallbacks() == 1);
    REQUIRE(said.size() == 1);  // through the diagnostics sink, not std::cerr
    CHECK(said[0].level == aancf::diagnostic_level::warning);
    CHECK(said[0].source == "schur_complement_solver");
    CHECK_THAT(said[0].message, Catch::Contains("SparseLU"));
    CHECK(plain.using_fallback());  // SparseLU for the rest of this pattern's life
    plain.solve(G2, f, g, x, y);
    CHECK((x - x_expected).lpNorm<Eigen::Infinity>() < 1e-12);
    CHECK((y - y_expected).lpNorm<Eigen::Infinity>() < 1e-12);
    // a new pattern tries Cholesky again: the fallback is per pattern, the count is the solver's life
    plain.analyzePattern(A, G);
    CHECK_FALSE(plain.using_fallback());
    plain.factorize(A, G);
    REQUIRE(plain.info() == Eigen::Success);
    CHECK_FALSE(plain.using_fallback());
    CHECK(plain.fallbacks() == 1);
    plain.solve(G, f, g, x, y);
    dense_solution(A_dense, G_dense, f, g, x_expected, y_expected);
    CHECK((x - x_expected).lpNorm<Eigen::Infinity>() < 1e-13);
    CHECK((y - y_expected).lpNorm<Eigen::Infinity>() < 1e-13);
}

TEST_CASE("the cable problem fills the upper pattern with the symmetric part of the whole iteration matrix",
          "[linear_solver][assembly]") {
    // A symmetric solver gets the upper triangle, filled by the element's symmetric kernel (half the
    // tangent); it must equal the upper triangle of the symmetrised whole matrix (filled from the combined
    // tangent) to round-off of the largest entry, in a moving, strained, damped state with a point mass,
    // for both the green/geometric and the engineering/material elements. The forces and damping powers of
    // the two paths are the same computation in the same order: equal to round-off as well.
    auto check = [](auto element_tag) {
        using element = decltype(element_tag);
        aancf::cable_problem<element> cable(aancf::line_mesh<double>(3.0, 7),
                                            aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1), {},
                                            Eigen::Vector2d(0, -9.81));
        cable.add_point_mass({cable.mesh().node_at(4).id, 0.5});
        Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0}), q_dot(q.size());
        for (Eigen::Index i = 0; i < q.size(); ++i) {
            q(i) += 1e-3 * std::sin(0.7 * double(i));
            q_dot(i) = std::cos(0.3 * double(i));
        }
        sparse upper_matrix = cable.iteration_matrix_pattern(true), whole = cable.iteration_matrix_pattern(false);
        Eigen::VectorXd Q_upper, Q_whole;
        double power_upper = 0, power_whole = 0;
        cable.forces_and_iteration_matrix(0.0, q, q_dot, 0.9, 1.5e-4, 1.9e-8, true, Q_upper, upper_matrix,
                                          &power_upper);
        cable.forces_and_iteration_matrix(0.0, q, q_dot, 0.9, 1.5e-4, 1.9e-8, true, Q_whole, whole, &power_whole);
        const Eigen::MatrixXd U = Eigen::MatrixXd(upper_matrix), W = Eigen::MatrixXd(whole);
        const Eigen::MatrixXd W_upper = W.triangularView<Eigen::Upper>();
        CHECK(U.triangularView<Eigen::StrictlyLower>().toDenseMatrix().isZero(0));  // nothing below the diagonal
        CHECK((U - W_upper).cwiseAbs().maxCoeff() <= 1e-13 * W.cwiseAbs().maxCoeff());
        CHECK((W - W.transpose()).cwiseAbs().maxCoeff() <= 1e-13 * W.cwiseAbs().maxCoeff());
        CHECK((Q_upper - Q_whole).lpNorm<Eigen::Infinity>() <= 1e-13 * Q_whole.lpNorm<Eigen::Infinity>());
        CHECK(power_upper == Approx(power_whole).epsilon(1e-12));
        CHECK(power_whole == Approx(cable.damping_power(q, q_dot)).epsilon(1e-12));
        CHECK(power_whole > 0);
        // c_M M alone is the mass matrix (with the point mass on node 4's position rows)
        cable.forces_and_iteration_matrix(0.0, q, q_dot, 1.0, 0.0, 0.0, false, Q_whole, whole);
        const Eigen::MatrixXd mass = Eigen::MatrixXd(cable.mass_matrix());
        CHECK((Eigen::MatrixXd(whole) - mass).cwiseAbs().maxCoeff() <= 1e-13 * mass.cwiseAbs().maxCoeff());
        CHECK(mass(16, 16) - mass(15, 15) > 0.4);  // the 0.5 kg point mass sits on node 4's x row (16)
    };
    check(aancf::ancf_cable_element<double>{1.0, aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1)});
    check(aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::material_curvature>{
        1.0, aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1)});
}

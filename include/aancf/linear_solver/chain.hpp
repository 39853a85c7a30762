#pragma once
/// @file chain.hpp
/// A saddle-point solver for a chain of 4 x 4 (planar) or 6 x 6 (spatial) node blocks (THEORY.md section 3): the
/// HHT iteration system
///
///     [ A   G^T ] [ x ]   [ f ]
///     [ G   0   ] [ y ] = [ g ]
///
/// where A is block tridiagonal in the nodes (with b = NodeSize coordinates per node, 4 planar or 6 spatial,
/// node j owns x(b j .. b j + b - 1); an element couples nodes i and i + 1, a point mass or a support acts
/// within one node) and the rows of G are supports.
///
/// How the constraints are handled, and why. A row of G that acts within one node j (every support:
/// pinned, clamped, prescribed, slider) is eliminated exactly by a null-space method at that node:
/// G_j^T = Q_j [R_j; 0] (Householder QR of the m_j x b block, Q_j orthogonal), so in the rotated
/// coordinates x^_j = Q_j^T x_j the first m_j are fixed by the constraint, R_j^T x^_j,a = g_j, and the
/// other b - m_j are free. The chain is factorised on the free coordinates only (the fixed ones become
/// decoupled identity rows), so the b x b block structure stays, nothing is added to A and no Schur
/// complement is needed; the multipliers follow from the fixed rows, R_j y_j = (f^ - A^ x^)_j,a. The
/// augmented Schur approach of schur_complement_solver needs a weight w (A + w G^T G), three more chain
/// solves per factorisation and a dense m x m Schur matrix, and w mixes the scale of the stiffest DOF
/// into the root node's block; the elimination has none of this, and it removes the directions along
/// which A need not be positive definite (a clamped root's slope, whose tiny mass can lose against a
/// negative geometric stiffness): only the reduced matrix Z^T A Z must be.
///
/// Rows of G that couple different nodes (a user constraint between distant nodes) are the documented
/// fallback: they are kept as a dense Schur complement over the reduced chain (one chain solve per such
/// row and factorisation; exact, but meant for a few rows). A that is not block tridiagonal in b x b
/// node blocks (a size that is not a multiple of b, or an entry coupling nodes i and j with |i - j| > 1)
/// is refused with std::invalid_argument by analyzePattern().
///
/// The factorisation is a block Cholesky factorisation of A^, twisted ("burn at both ends"): nodes 0 .. m - 1
/// are eliminated from the top, n - 1 .. m + 1 from the bottom, and the meeting node m = (n - 1) / 2 last.
/// That is the Cholesky factorisation of A^ in the order 0, 1, .., m - 1, n - 1, .., m + 1, m, which makes no
/// fill on a chain, so every pivot is a Cholesky pivot and all are positive exactly when A^ is positive
/// definite: from the top L_j L_j^T = A^_jj - W_j-1^T W_j-1 with W_j = L_j^-1 A^_j,j+1, from the bottom
/// L_j L_j^T = A^_jj - X_j+1^T X_j+1 with X_j = L_j^-1 A^_j,j-1, and at m both are subtracted; about 300
/// flops per node for b = 4. It is kept as the block LDL^T of A itself, the scaling folded in: the inverse
/// pivot blocks D'_j^-1 = S_j L_j^-T L_j^-1 S_j, and in the coupling block of nodes j and j + 1 either
/// U_j = S_j L_j^-T W_j S_j+1^-1 (from the top, j < m) or V_j+1^T = S_j^-1 X_j+1^T L_j+1^-1 S_j+1 (from the
/// bottom). A solve is then three b x b products per node and reads the right-hand side and 3 b^2 doubles of
/// factor per node (384 B for b = 4), and it sweeps both halves at once, each loop step advancing both: their
/// two chains of dependent products, and their memory reads, overlap, and these are what bound a chain's solve.
/// Measured on a chain of 4 x 4 blocks, the solve alone, against the untwisted Cholesky (kept as L_jj^-1 and
/// the two couplings with the scaling apart: 512 B of factor and two more passes over the vector per node):
/// 0.75x the time on 1e2 and 1e3 nodes, 0.65x on 1e5 and 4e5.
/// Before it, A^ is scaled symmetrically by its diagonal, S A^ S with S_ii = 1/sqrt(A^_ii), so every pivot
/// is relative to one: a pivot below `pivot_tolerance` (1e-13 by default, ~500 eps) means A^ is not positive
/// definite to working precision, and info() is NumericalIssue (the stepper then rejects the step and halves
/// it). The scaling makes the test independent of units and of the element length (EA/L, EI/L^3 and rho A L
/// differ by 20 orders of magnitude between the position and slope rows of a finely meshed cable).
/// Only the upper triangle of A is read (a full A is accepted as well); all memory is sized by
/// analyzePattern(): factorize() and solve() allocate nothing.
///
/// The non-symmetric variant (Symmetric = false: chain_lu_solver, spatial_chain_lu_solver) reads the whole of A and
/// factorises it by block LU in the same twisted order, each pivot block by LU with partial pivoting: from the top
/// D_j = A^_jj - L_j-1 A^_j-1,j with L_j = A^_j+1,j D_j^-1, from the bottom E_j = A^_jj - K_j+1 A^_j+1,j with
/// K_j = A^_j-1,j E_j^-1, both subtracted at the meeting node; it keeps D_j^-1, U_j = D_j^-1 A^_j,j+1 and L_j from
/// the top, E_j^-1, K_j and V_j = E_j^-1 A^_j,j-1 from the bottom (the symmetric factor's L_j and K_j are U_j^T
/// and V_j^T, which it does not store). The supports are eliminated as above: the rotation needs no symmetry, and
/// the multipliers come from the fixed rows, R y = (f^ - A^ x^)_fixed, as before. For iteration matrices whose
/// tangent is not symmetric (a slipping contact's friction, the objective Kelvin-Voigt damping in space, follower
/// loads), where the symmetric part that the Cholesky variant factorises costs Newton its quadratic convergence.
/// No pivoting between nodes: it needs the pivot blocks of the scaled matrix to stay regular, as they do for an
/// iteration matrix M + ... whose unsymmetric part is small against its symmetric one (a pivot below
/// pivot_tolerance is reported through info(), as an indefinite one is by the Cholesky variant).
///
///     aancf::hht_index3<aancf::chain_solver> stepper(options);      // or directly:
///     aancf::chain_solver solver;
///     solver.analyzePattern(A, G); solver.factorize(A, G); solver.solve(G, f, g, x, y);
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace aancf {

/// The chain solver for node blocks of NodeSize coordinates: 4 for the planar cable, 6 for the spatial one; block
/// Cholesky of the upper triangle (Symmetric) or block LU of the whole matrix (see the file comment).
template <int NodeSize, bool Symmetric = true>
class block_chain_solver {
public:
    using sparse_matrix = Eigen::SparseMatrix<double>;
    using vector = Eigen::VectorXd;
    static constexpr bool symmetric = Symmetric;
    static constexpr const char* name =
        Symmetric ? (NodeSize == 4 ? "chain" : "chain6") : (NodeSize == 4 ? "chain-lu" : "chain6-lu");
    static constexpr int node_size = NodeSize;

    /// A pivot of the diagonally scaled matrix below this means "not positive definite" (see the file comment).
    double pivot_tolerance = 1e-13;

    /// Reads the patterns: which entries of A go into which node block, which rows of G act within one
    /// node. Throws std::invalid_argument if A is not a chain of NodeSize x NodeSize node blocks.
    void analyzePattern(const sparse_matrix& A, const sparse_matrix& G);

    /// Factorises the reduced chain (and the Schur matrix of coupling rows, if any).
    void factorize(const sparse_matrix& A, const sparse_matrix& G);

    Eigen::ComputationInfo info() const { return info_; }
    /// The chain solver has no fallback: an indefinite reduced matrix is reported through info().
    std::size_t fallbacks() const { return 0; }
    /// Rows of G that couple different nodes (kept as a dense Schur complement).
    std::size_t coupling_rows() const { return coupling_rows_.size(); }

    /// x and y of the saddle-point system, with G as passed to factorize() (a modified Newton iteration
    /// keeps the factorised constraint Jacobian as it keeps the factorised A).
    void solve(const sparse_matrix& /*G*/, const vector& f, const vector& g, vector& x, vector& y);

private:
    using block_matrix = Eigen::Matrix<double, NodeSize, NodeSize>;
    using block_vector = Eigen::Matrix<double, NodeSize, 1>;
    using r_matrix = Eigen::Matrix<double, NodeSize, Eigen::Dynamic, 0, NodeSize, NodeSize>;

    struct g_entry {
        Eigen::Index value;  ///< index into G's values
        int row, col;        ///< local row (in the support or the coupling rows) and column (local or global)
    };
    /// The rows of G acting within one node, and what the solve needs of the rotated A around it.
    struct support {
        Eigen::Index node = 0;
        std::vector<Eigen::Index> rows;  ///< rows of G, in the order of the local rows
        std::vector<g_entry> entries;
        block_matrix rotation, r_factor;       ///< Q and [R; 0] of G_j^T = Q [R; 0]
        block_matrix diagonal, left, right;    ///< A^_jj, A^_{j-1,j}, A^_{j,j+1} before the elimination
        block_matrix left_lower, right_lower;  ///< A^_{j,j-1}, A^_{j+1,j} (the non-symmetric variant's)
        block_vector fixed;                    ///< the fixed coordinates of the current solve (zero beyond m)
    };

    block_matrix& diagonal(Eigen::Index j) { return blocks_[static_cast<std::size_t>(2 * j)]; }
    block_matrix& coupling(Eigen::Index j) { return blocks_[static_cast<std::size_t>(2 * j + 1)]; }
    /// A_{j+1,j} of the non-symmetric variant (then L_j from the top, V_j+1 from the bottom).
    block_matrix& lower(Eigen::Index j) { return lower_[static_cast<std::size_t>(j)]; }

    /// Rotates each support node into its constraint frame, keeps the rotated blocks, and decouples the
    /// fixed coordinates. False if a node's constraint rows are dependent or more than 4.
    bool rotate_supports(const sparse_matrix& G);

    /// Scales by the diagonal and factorises the chain in place, twisted (see the file comment): the inverse
    /// pivot blocks D'_j^-1 in the diagonal blocks, U_j (j < m) and V_j+1^T (j >= m) in the coupling blocks.
    /// False if a pivot is not positive (to pivot_tolerance) or not finite.
    bool scale_and_factorize() {
        for (Eigen::Index j = 0; j < nodes_; ++j) {
            const block_matrix& d = diagonal(j);
            for (int k = 0; k < NodeSize; ++k) {
                const double a = d(k, k);
                if (!(a > 0) || !std::isfinite(a)) return false;
                scale_(NodeSize * j + k) = 1 / std::sqrt(a);
            }
        }
        for (Eigen::Index j = 0; j < nodes_; ++j) {
            const auto s = scale_.segment<NodeSize>(NodeSize * j);
            block_matrix& d = diagonal(j);
            d = s.asDiagonal() * d * s.asDiagonal();
            if (j + 1 < nodes_)
                coupling(j) =
                    s.asDiagonal() * coupling(j) * scale_.segment<NodeSize>(NodeSize * j + NodeSize).asDiagonal();
            if (!Symmetric && j + 1 < nodes_)
                lower(j) = scale_.segment<NodeSize>(NodeSize * j + NodeSize).asDiagonal() * lower(j) * s.asDiagonal();
        }
        if constexpr (!Symmetric) return factorize_lu();
        const Eigen::Index m = meeting_node();
        block_matrix l_inverse, w, x;  // W_j-1 = L_j-1^-1 A^_j-1,j from above, X_j+1 = L_j+1^-1 A^_j+1,j from below
        for (Eigen::Index j = 0; j < m; ++j) {  // from the top: d_j = A^_jj - W_j-1^T W_j-1 = L_j L_j^T
            block_matrix& d = diagonal(j);
            if (j > 0) d.noalias() -= w.transpose() * w;
            if (!invert_cholesky_factor(d, l_inverse)) return false;
            w.noalias() = l_inverse * coupling(j);
            coupling(j).noalias() = l_inverse.transpose() * w;  // U_j = S_j L_j^-T W_j S_j+1^-1
            coupling(j) = scale_.segment<NodeSize>(NodeSize * j).asDiagonal() * coupling(j) *
                          scale_.segment<NodeSize>(NodeSize * (j + 1)).cwiseInverse().asDiagonal();
            keep_inverse_pivot(j, l_inverse);
        }
        for (Eigen::Index j = nodes_ - 1; j > m; --j) {  // from the bottom: e_j = A^_jj - X_j+1^T X_j+1 = L_j L_j^T
            block_matrix& d = diagonal(j);
            if (j + 1 < nodes_) d.noalias() -= x.transpose() * x;
            if (!invert_cholesky_factor(d, l_inverse)) return false;
            x.noalias() = l_inverse * coupling(j - 1).transpose();
            coupling(j - 1).noalias() = x.transpose() * l_inverse;  // V_j^T = S_j-1^-1 X_j^T L_j^-1 S_j
            coupling(j - 1) = scale_.segment<NodeSize>(NodeSize * (j - 1)).cwiseInverse().asDiagonal() *
                              coupling(j - 1) * scale_.segment<NodeSize>(NodeSize * j).asDiagonal();
            keep_inverse_pivot(j, l_inverse);
        }
        block_matrix& d = diagonal(m);  // the meeting node: t = A^_mm - W_m-1^T W_m-1 - X_m+1^T X_m+1
        if (m > 0) d.noalias() -= w.transpose() * w;
        if (m + 1 < nodes_) d.noalias() -= x.transpose() * x;
        if (!invert_cholesky_factor(d, l_inverse)) return false;
        keep_inverse_pivot(m, l_inverse);
        return true;
    }

    /// The node where the elimination from the top (nodes 0 .. m - 1) and from the bottom (n - 1 .. m + 1) meet.
    Eigen::Index meeting_node() const { return (nodes_ - 1) / 2; }

    /// The non-symmetric variant's twisted block LU of the scaled matrix (see the file comment), kept unscaled:
    /// diagonal(j) := D_j^-1 (or E_j^-1), from the top coupling(j) := U_j and lower(j) := L_j, from the bottom
    /// coupling(j - 1) := K_j and lower(j - 1) := V_j. False if a pivot block is singular to pivot_tolerance.
    bool factorize_lu() {
        const auto s = [this](Eigen::Index j) { return scale_.segment<NodeSize>(NodeSize * j).asDiagonal(); };
        const auto s_inverse = [this](Eigen::Index j) {
            return scale_.segment<NodeSize>(NodeSize * j).cwiseInverse().asDiagonal();
        };
        const Eigen::Index m = meeting_node();
        block_matrix inverse, from_top, from_bottom;  // L_j-1 A^_j-1,j and K_j+1 A^_j+1,j of the scaled matrix
        for (Eigen::Index j = 0; j < m; ++j) {
            block_matrix d = diagonal(j);
            if (j > 0) d -= from_top;
            if (!invert_pivot_block(d, inverse)) return false;
            const block_matrix upper = coupling(j), l = lower(j) * inverse;  // A^_j,j+1 and L_j
            from_top.noalias() = l * upper;
            coupling(j) = s(j) * (inverse * upper) * s_inverse(j + 1);
            lower(j) = s_inverse(j + 1) * l * s(j);
            diagonal(j) = s(j) * inverse * s(j);
        }
        for (Eigen::Index j = nodes_ - 1; j > m; --j) {
            block_matrix e = diagonal(j);
            if (j + 1 < nodes_) e -= from_bottom;
            if (!invert_pivot_block(e, inverse)) return false;
            const block_matrix k = coupling(j - 1) * inverse, below = lower(j - 1);  // K_j and A^_j,j-1
            from_bottom.noalias() = k * below;
            coupling(j - 1) = s_inverse(j - 1) * k * s(j);
            lower(j - 1) = s(j) * (inverse * below) * s_inverse(j - 1);
            diagonal(j) = s(j) * inverse * s(j);
        }
        block_matrix t = diagonal(m);
        if (m > 0) t -= from_top;
        if (m + 1 < nodes_) t -= from_bottom;
        if (!invert_pivot_block(t, inverse)) return false;
        diagonal(m) = s(m) * inverse * s(m);
        return true;
    }

    /// inverse = d^-1 by Gauss-Jordan elimination with partial pivoting, whose pivots are those of d's LU with
    /// partial pivoting (U's diagonal); false if a pivot is below pivot_tolerance (d scaled to a unit diagonal) or
    /// the inverse is not finite. (Eigen's PartialPivLU of the fixed-size block took its inverse through the
    /// dynamic-size triangular solver: three quarters of the non-symmetric factorisation.)
    bool invert_pivot_block(const block_matrix& d, block_matrix& inverse) const {
        block_matrix a = d;
        inverse.setIdentity();
        for (int k = 0; k < NodeSize; ++k) {
            int p = k;  // the row of the largest |a_ik|, i >= k
            for (int i = k + 1; i < NodeSize; ++i)
                if (std::abs(a(i, k)) > std::abs(a(p, k))) p = i;
            if (!(std::abs(a(p, k)) > pivot_tolerance)) return false;
            if (p != k) {
                a.row(p).swap(a.row(k));
                inverse.row(p).swap(inverse.row(k));
            }
            const double reciprocal = 1 / a(k, k);
            a.row(k) *= reciprocal;
            inverse.row(k) *= reciprocal;
            for (int i = 0; i < NodeSize; ++i) {
                const double factor = a(i, k);
                if (i == k || factor == 0) continue;
                a.row(i) -= factor * a.row(k);
                inverse.row(i) -= factor * inverse.row(k);
            }
        }
        return inverse.allFinite();
    }

    /// d = L L^T (Cholesky, in the lower triangle of d) and l_inverse = L^-1. False if a pivot is not above
    /// pivot_tolerance or not finite.
    bool invert_cholesky_factor(block_matrix& d, block_matrix& l_inverse) const {
        double inverse[NodeSize];
        for (int k = 0; k < NodeSize; ++k) {
            double pivot = d(k, k);
            for (int p = 0; p < k; ++p) pivot -= d(k, p) * d(k, p);
            if (!(pivot > pivot_tolerance) || !std::isfinite(pivot)) return false;
            const double l = std::sqrt(pivot);
            d(k, k) = l;
            inverse[k] = 1 / l;
            for (int i = k + 1; i < NodeSize; ++i) {
                double v = d(i, k);
                for (int p = 0; p < k; ++p) v -= d(i, p) * d(k, p);
                d(i, k) = v * inverse[k];
            }
        }
        l_inverse.setZero();
        for (int c = 0; c < NodeSize; ++c) {
            l_inverse(c, c) = inverse[c];
            for (int r = c + 1; r < NodeSize; ++r) {
                double v = 0;
                for (int p = c; p < r; ++p) v -= d(r, p) * l_inverse(p, c);
                l_inverse(r, c) = v * inverse[r];
            }
        }
        return true;
    }

    /// diagonal(j) := D'_j^-1 = S_j L_j^-T L_j^-1 S_j, the inverse pivot block of the unscaled matrix.
    void keep_inverse_pivot(Eigen::Index j, const block_matrix& l_inverse) {
        const auto s = scale_.segment<NodeSize>(NodeSize * j);
        block_matrix& d = diagonal(j);
        d.noalias() = l_inverse.transpose() * l_inverse;
        d = s.asDiagonal() * d * s.asDiagonal();
    }

    // The node products of a solve, written out so that they are inlined: Eigen's fixed-size products were
    // calls at -O2 (measured: a solve on 36 elements takes 27 % less time written out). The node's values are
    // gathered into local arrays, so that no product stores through a pointer that may alias the factor.
    /// out = M x.
    EIGEN_ALWAYS_INLINE static void multiply(const block_matrix& M, const double* x, double* out) {
        const double* m = M.data();  // column-major: m[NodeSize * c + r] = M(r, c)
        for (int r = 0; r < NodeSize; ++r) out[r] = m[r] * x[0];
        for (int c = 1; c < NodeSize; ++c)
            for (int r = 0; r < NodeSize; ++r) out[r] += m[NodeSize * c + r] * x[c];
    }
    /// out -= M x.
    EIGEN_ALWAYS_INLINE static void multiply_subtract(const block_matrix& M, const double* x, double* out) {
        const double* m = M.data();
        for (int c = 0; c < NodeSize; ++c)
            for (int r = 0; r < NodeSize; ++r) out[r] -= m[NodeSize * c + r] * x[c];
    }
    /// out -= M^T x (each entry a dot product of a column of M, summed in pairs).
    EIGEN_ALWAYS_INLINE static void transpose_multiply_subtract(const block_matrix& M, const double* x, double* out) {
        const double* m = M.data();
        for (int r = 0; r < NodeSize; ++r) {
            const double* column = m + NodeSize * r;
            double even = 0, odd = 0;
            for (int c = 0; c < NodeSize; c += 2) even += column[c] * x[c], odd += column[c + 1] * x[c + 1];
            out[r] -= even + odd;
        }
    }

    /// out -= C^T x (Transposed) or C x: a coupling block is read transposed by the sweep from the top and
    /// the back substitution of the bottom half, as it is by the other two.
    template <bool Transposed>
    EIGEN_ALWAYS_INLINE static void coupling_subtract(const block_matrix& C, const double* x, double* out) {
        if (Transposed)
            transpose_multiply_subtract(C, x, out);
        else
            multiply_subtract(C, x, out);
    }
    /// One node of the forward sweeps: z = b_j - C^T z from the top, z = b_j - C z from the bottom (the
    /// elimination of the neighbour carried in z, skipped at the first node of a sweep), then b_j := D'_j^-1 z.
    template <bool Transposed>
    EIGEN_ALWAYS_INLINE void eliminate(Eigen::Index j, const block_matrix* coupling_block, double* data,
                                       double* z) const {
        double* const b = data + NodeSize * j;
        double v[NodeSize], w[NodeSize];
        std::copy(b, b + NodeSize, v);
        if (coupling_block) coupling_subtract<Transposed>(*coupling_block, z, v);
        multiply(blocks_[static_cast<std::size_t>(2 * j)], v, w);
        std::copy(w, w + NodeSize, b);
        std::copy(v, v + NodeSize, z);
    }
    /// One node of the back substitution: x_j = b_j - C x_neighbour (b_j holding D'_j^-1 z_j), or C^T.
    template <bool Transposed>
    EIGEN_ALWAYS_INLINE static void substitute(const block_matrix& coupling_block, const double* neighbour, double* x) {
        double v[NodeSize];
        std::copy(x, x + NodeSize, v);
        coupling_subtract<Transposed>(coupling_block, neighbour, v);
        std::copy(v, v + NodeSize, x);
    }

    /// b := A_reduced^-1 b, twisted (see the file comment): the sweeps from the top and from the bottom are
    /// independent of each other, and each step of the loops below advances both, so that the two chains of
    /// dependent node products (and their memory reads) overlap.
    template <class Vector>
    void solve_reduced(Vector& b) const {
        double* const data = b.data();
        const Eigen::Index n = nodes_, m = meeting_node(), below = n - 1 - m;  // m nodes above, below >= m below
        double top[NodeSize] = {}, bottom[NodeSize] = {};
        const block_matrix* const block = blocks_.data();
        // from the top, the coupling to the node above: U_j-1^T (symmetric) or L_j-1; at the bottom V_j^T or V_j
        const block_matrix* const lower = lower_.data();
        const auto above = [&](Eigen::Index i) { return Symmetric ? block + 2 * i - 1 : lower + i - 1; };  // i >= 1
        for (Eigen::Index i = 0; i < below; ++i) {  // top: node i; bottom: node n - 1 - i
            if (i < m) eliminate<Symmetric>(i, i > 0 ? above(i) : nullptr, data, top);
            const Eigen::Index j = n - 1 - i;
            eliminate<false>(j, i > 0 ? block + 2 * j + 1 : nullptr, data, bottom);
        }
        {  // the meeting node: x_m = D'_m^-1 (b_m - U_m-1^T z_m-1 - V_m+1^T y_m+1)
            double* const b_m = data + NodeSize * m;
            double v[NodeSize];
            std::copy(b_m, b_m + NodeSize, v);
            if (m > 0) coupling_subtract<Symmetric>(*above(m), top, v);
            if (below > 0) coupling_subtract<false>(block[2 * m + 1], bottom, v);
            multiply(block[2 * m], v, b_m);
        }
        for (Eigen::Index i = 1; i <= below;
             ++i) {  // outwards: top x_j = w_j - U_j x_j+1, bottom x_j = u_j - V_j x_j-1
            if (i <= m) {
                const Eigen::Index j = m - i;
                substitute<false>(block[2 * j + 1], data + NodeSize * (j + 1), data + NodeSize * j);
            }
            const Eigen::Index j = m + i;
            substitute<Symmetric>(*above(j), data + NodeSize * (j - 1), data + NodeSize * j);
        }
    }

    /// G^_c x^ restricted to the fixed coordinates: the part of the coupling rows that the supports fix.
    Eigen::VectorXd& coupling_rows_hat_fixed(const vector& g);

    bool factorize_coupling_rows(const sparse_matrix& G);

    Eigen::Index nodes_ = 0;
    std::vector<block_matrix> blocks_;  ///< A^_00, A^_01, A^_11, A^_12, ... (then D'_j^-1, U_j or V_j+1^T)
    std::vector<block_matrix> lower_;   ///< the non-symmetric variant's A^_10, A^_21, ... (then L_j or V_j+1)
    /// A value k -> index into blocks_ (as doubles), or -2 - the index into lower_ (as doubles), -1 if not read
    std::vector<int> destination_;
    Eigen::VectorXd scale_, work_;
    std::vector<support> supports_;
    std::ptrdiff_t empty_rows_ = 0;
    std::vector<Eigen::Index> coupling_rows_;
    std::vector<g_entry> coupling_entries_;
    Eigen::MatrixXd coupling_hat_, coupling_free_, coupling_solutions_;
    Eigen::VectorXd coupling_rhs_, coupling_multipliers_;
    Eigen::PartialPivLU<Eigen::MatrixXd> coupling_schur_;
    Eigen::ComputationInfo info_ = Eigen::InvalidInput;
};

// The members that use dynamic-size dense algebra (Householder QR, LU and products of the coupling rows),
// defined outside the class so that an explicit instantiation declaration (AANCF_COMPILED_INSTANCES, below)
// keeps them out of the files that use a compiled instance: they are most of the solver's compile time
// (measured at -O2: a file that runs the stepper on a cable with chain_solver, 35 s; with the instance, 9 s).
template <int NodeSize, bool Symmetric>
void block_chain_solver<NodeSize, Symmetric>::analyzePattern(const sparse_matrix& A, const sparse_matrix& G) {
    if (A.rows() != A.cols() || A.rows() % node_size != 0 || A.rows() == 0)
        throw std::invalid_argument("block_chain_solver: A is " + std::to_string(A.rows()) + " x " +
                                    std::to_string(A.cols()) + ", not a square matrix of " + std::to_string(NodeSize) +
                                    " x " + std::to_string(NodeSize) + " node blocks");
    if (G.cols() != A.cols())
        throw std::invalid_argument("block_chain_solver: G has " + std::to_string(G.cols()) + " columns, A has " +
                                    std::to_string(A.cols()));
    nodes_ = A.rows() / node_size;
    blocks_.assign(static_cast<std::size_t>(2 * nodes_ - 1), block_matrix::Zero());
    lower_.assign(Symmetric ? 0 : static_cast<std::size_t>(nodes_ - 1), block_matrix::Zero());
    scale_.resize(A.rows());
    work_.resize(A.rows());
    destination_.assign(static_cast<std::size_t>(A.nonZeros()), -1);
    for (Eigen::Index c = 0; c < A.outerSize(); ++c)
        for (sparse_matrix::InnerIterator it(A, c); it; ++it) {
            const Eigen::Index r = it.row(), upper_row = std::min(r, c), upper_col = std::max(r, c);
            const Eigen::Index I = upper_row / node_size, J = upper_col / node_size;
            if (J - I > 1)
                throw std::invalid_argument("block_chain_solver: A has an entry at (" + std::to_string(r) + ", " +
                                            std::to_string(c) + "), which couples nodes " + std::to_string(I) +
                                            " and " + std::to_string(J) +
                                            ": not a chain (use schur_complement_solver)");
            const auto k = static_cast<std::size_t>(&it.value() - A.valuePtr());
            const int within = static_cast<int>((r % node_size) + node_size * (c % node_size));
            if (r / node_size > c / node_size) {  // a lower coupling block A_{J,I}
                if (!Symmetric) destination_[k] = -2 - static_cast<int>(I * NodeSize * NodeSize + within);
                continue;
            }
            if (Symmetric && r > c) continue;  // the upper triangle is read
            destination_[k] = static_cast<int>((2 * I + (J - I)) * NodeSize * NodeSize + within);
        }

    // rows of G: within one node (eliminated) or coupling nodes (Schur complement)
    std::vector<Eigen::Index> first(static_cast<std::size_t>(G.rows()), nodes_), last(first.size(), -1);
    for (Eigen::Index c = 0; c < G.outerSize(); ++c)
        for (sparse_matrix::InnerIterator it(G, c); it; ++it) {
            auto k = static_cast<std::size_t>(it.row());
            first[k] = std::min(first[k], c / node_size);
            last[k] = std::max(last[k], c / node_size);
        }
    supports_.clear();
    coupling_rows_.clear();
    coupling_entries_.clear();
    std::vector<int> support_of_node(static_cast<std::size_t>(nodes_), -1), local_row(first.size(), -1);
    for (std::size_t k = 0; k < first.size(); ++k) {
        if (last[k] < 0) continue;  // an empty row: a singular constraint, found by factorize()
        if (first[k] != last[k]) {
            local_row[k] = static_cast<int>(coupling_rows_.size());
            coupling_rows_.push_back(static_cast<Eigen::Index>(k));
            continue;
        }
        int& s = support_of_node[static_cast<std::size_t>(first[k])];
        if (s < 0) {
            s = static_cast<int>(supports_.size());
            supports_.emplace_back();
            supports_.back().node = first[k];
        }
        local_row[k] = static_cast<int>(supports_[static_cast<std::size_t>(s)].rows.size());
        supports_[static_cast<std::size_t>(s)].rows.push_back(static_cast<Eigen::Index>(k));
    }
    empty_rows_ = std::count(last.begin(), last.end(), Eigen::Index(-1));
    for (Eigen::Index c = 0; c < G.outerSize(); ++c)
        for (sparse_matrix::InnerIterator it(G, c); it; ++it) {
            const auto k = static_cast<std::size_t>(it.row());
            const auto value = static_cast<Eigen::Index>(&it.value() - G.valuePtr());
            if (first[k] == last[k]) {
                auto& s = supports_[static_cast<std::size_t>(support_of_node[static_cast<std::size_t>(first[k])])];
                s.entries.push_back({value, local_row[k], static_cast<int>(c % node_size)});
            } else {
                coupling_entries_.push_back({value, local_row[k], static_cast<int>(c)});
            }
        }
    const auto m_c = static_cast<Eigen::Index>(coupling_rows_.size());
    coupling_hat_.setZero(m_c, A.rows());
    coupling_free_.setZero(m_c, A.rows());
    coupling_solutions_.setZero(A.rows(), m_c);
    coupling_rhs_.setZero(m_c);
    coupling_multipliers_.setZero(m_c);
    if (m_c > 0) coupling_schur_.compute(Eigen::MatrixXd::Identity(m_c, m_c));
    info_ = Eigen::Success;
}

template <int NodeSize, bool Symmetric>
void block_chain_solver<NodeSize, Symmetric>::factorize(const sparse_matrix& A, const sparse_matrix& G) {
    info_ = Eigen::NumericalIssue;
    if (empty_rows_ > 0) return;  // a constraint row with no entries is singular
    for (block_matrix& b : blocks_) b.setZero();
    for (block_matrix& b : lower_) b.setZero();
    double* storage = blocks_.front().data();
    double* lower_storage = lower_.empty() ? nullptr : lower_.front().data();
    const double* values = A.valuePtr();
    for (std::size_t k = 0; k < destination_.size(); ++k) {
        if (destination_[k] >= 0)
            storage[destination_[k]] += values[k];
        else if (destination_[k] <= -2)
            lower_storage[-2 - destination_[k]] += values[k];
    }
    if constexpr (Symmetric) {
        for (Eigen::Index j = 0; j < nodes_; ++j) {  // mirror the diagonal blocks' upper triangle
            block_matrix& d = diagonal(j);
            for (int c = 0; c < NodeSize; ++c)
                for (int r = c + 1; r < NodeSize; ++r) d(r, c) = d(c, r);
        }
    }
    if (!rotate_supports(G)) return;
    if (!scale_and_factorize()) return;
    if (!coupling_rows_.empty() && !factorize_coupling_rows(G)) return;
    info_ = Eigen::Success;
}

template <int NodeSize, bool Symmetric>
void block_chain_solver<NodeSize, Symmetric>::solve(const sparse_matrix& /*G*/, const vector& f, const vector& g,
                                                    vector& x, vector& y) {
    // x is solved for in place (x may be f itself: then f is copied first)
    const vector& rhs = &x == &f ? (work_ = f) : f;
    x = rhs;
    y.resize(g.size());
    // right-hand side in rotated coordinates, the fixed coordinates moved to it
    for (support& s : supports_) {
        const auto m = static_cast<Eigen::Index>(s.rows.size());
        s.fixed.setZero();  // R^T x^_fixed = g_j (forward substitution, R upper triangular)
        for (Eigen::Index k = 0; k < m; ++k) {
            double v = g(s.rows[static_cast<std::size_t>(k)]);
            for (Eigen::Index p = 0; p < k; ++p) v -= s.r_factor(p, k) * s.fixed(p);
            s.fixed(k) = v / s.r_factor(k, k);
        }
        x.segment<NodeSize>(NodeSize * s.node) = s.rotation.transpose() * rhs.segment<NodeSize>(NodeSize * s.node);
    }
    for (const support& s : supports_) {
        const Eigen::Index j = s.node;
        x.segment<NodeSize>(NodeSize * j).noalias() -= s.diagonal * s.fixed;
        if (j > 0) x.segment<NodeSize>(NodeSize * (j - 1)).noalias() -= s.left * s.fixed;
        if (j + 1 < nodes_) {
            if constexpr (Symmetric)
                x.segment<NodeSize>(NodeSize * (j + 1)).noalias() -= s.right.transpose() * s.fixed;
            else
                x.segment<NodeSize>(NodeSize * (j + 1)).noalias() -= s.right_lower * s.fixed;
        }
    }
    for (const support& s : supports_) x.segment(NodeSize * s.node, static_cast<Eigen::Index>(s.rows.size())).setZero();
    if (!coupling_rows_.empty()) {
        coupling_rhs_ = coupling_rows_hat_fixed(g);  // G^_c,fixed a - g_c
        solve_reduced(x);
        coupling_rhs_.noalias() += coupling_free_ * x;
        coupling_multipliers_ = coupling_schur_.solve(coupling_rhs_);
        x.noalias() -= coupling_solutions_ * coupling_multipliers_;
    } else {
        solve_reduced(x);
    }
    for (const support& s : supports_) x.segment<NodeSize>(NodeSize * s.node) += s.fixed;  // x^ (rotated)
    // multipliers from the fixed rows: R y = (f^ - A^ x^ - G^_c^T y_c)_fixed
    for (support& s : supports_) {
        const Eigen::Index j = s.node, m = static_cast<Eigen::Index>(s.rows.size());
        block_vector r = s.rotation.transpose() * rhs.segment<NodeSize>(NodeSize * j);
        r.noalias() -= s.diagonal * x.segment<NodeSize>(NodeSize * j);
        if (j > 0) {
            if constexpr (Symmetric)
                r.noalias() -= s.left.transpose() * x.segment<NodeSize>(NodeSize * (j - 1));
            else
                r.noalias() -= s.left_lower * x.segment<NodeSize>(NodeSize * (j - 1));
        }
        if (j + 1 < nodes_) r.noalias() -= s.right * x.segment<NodeSize>(NodeSize * (j + 1));
        if (!coupling_rows_.empty())
            r.noalias() -= coupling_hat_.middleCols<NodeSize>(NodeSize * j).transpose() * coupling_multipliers_;
        for (Eigen::Index k = m - 1; k >= 0; --k) {  // R y_j = r (back substitution)
            for (Eigen::Index p = k + 1; p < m; ++p) r(k) -= s.r_factor(k, p) * r(p);
            r(k) /= s.r_factor(k, k);
            y(s.rows[static_cast<std::size_t>(k)]) = r(k);
        }
    }
    for (std::size_t k = 0; k < coupling_rows_.size(); ++k)
        y(coupling_rows_[k]) = coupling_multipliers_(static_cast<Eigen::Index>(k));
    for (const support& s : supports_)
        x.segment<NodeSize>(NodeSize * s.node) = (s.rotation * x.segment<NodeSize>(NodeSize * s.node)).eval();
}

template <int NodeSize, bool Symmetric>
bool block_chain_solver<NodeSize, Symmetric>::rotate_supports(const sparse_matrix& G) {
    const double* values = G.valuePtr();
    for (support& s : supports_) {
        const auto m = static_cast<Eigen::Index>(s.rows.size());
        if (m > node_size) return false;
        r_matrix transpose_block = r_matrix::Zero(NodeSize, m);
        for (const g_entry& e : s.entries) transpose_block(e.col, e.row) = values[e.value];
        Eigen::HouseholderQR<r_matrix> qr(transpose_block);
        s.rotation = qr.householderQ();
        s.r_factor.setZero();
        s.r_factor.topLeftCorner(m, m) = qr.matrixQR().topRows(m).template triangularView<Eigen::Upper>();
        const double largest = s.r_factor.diagonal().head(m).cwiseAbs().maxCoeff();
        if (!(s.r_factor.diagonal().head(m).cwiseAbs().minCoeff() > 1e-12 * largest)) return false;
        const Eigen::Index j = s.node;
        diagonal(j) = (s.rotation.transpose() * diagonal(j) * s.rotation).eval();
        if (j > 0) coupling(j - 1) = (coupling(j - 1) * s.rotation).eval();
        if (j + 1 < nodes_) coupling(j) = (s.rotation.transpose() * coupling(j)).eval();
        if constexpr (!Symmetric) {
            if (j > 0) lower(j - 1) = (s.rotation.transpose() * lower(j - 1)).eval();
            if (j + 1 < nodes_) lower(j) = (lower(j) * s.rotation).eval();
        }
    }
    // the rotated blocks, after every rotation (adjacent supports rotate a block twice) and before any
    // decoupling (which zeroes rows and columns of a neighbour's coupling block, whose multipliers need them)
    for (support& s : supports_) {
        const Eigen::Index j = s.node;
        s.diagonal = diagonal(j);
        s.left = j > 0 ? coupling(j - 1) : block_matrix::Zero();
        s.right = j + 1 < nodes_ ? coupling(j) : block_matrix::Zero();
        if constexpr (!Symmetric) {
            s.left_lower = j > 0 ? lower(j - 1) : block_matrix::Zero();
            s.right_lower = j + 1 < nodes_ ? lower(j) : block_matrix::Zero();
        }
    }
    for (support& s : supports_) {
        const Eigen::Index j = s.node, m = static_cast<Eigen::Index>(s.rows.size());
        diagonal(j).topRows(m).setZero();
        diagonal(j).leftCols(m).setZero();
        for (Eigen::Index k = 0; k < m; ++k) diagonal(j)(k, k) = 1;
        if (j > 0) coupling(j - 1).leftCols(m).setZero();
        if (j + 1 < nodes_) coupling(j).topRows(m).setZero();
        if constexpr (!Symmetric) {
            if (j > 0) lower(j - 1).topRows(m).setZero();
            if (j + 1 < nodes_) lower(j).leftCols(m).setZero();
        }
    }
    return true;
}

template <int NodeSize, bool Symmetric>
Eigen::VectorXd& block_chain_solver<NodeSize, Symmetric>::coupling_rows_hat_fixed(const vector& g) {
    coupling_multipliers_.setZero();
    for (const support& s : supports_)
        coupling_multipliers_.noalias() += coupling_hat_.middleCols<NodeSize>(NodeSize * s.node) * s.fixed;
    for (std::size_t k = 0; k < coupling_rows_.size(); ++k)
        coupling_multipliers_(static_cast<Eigen::Index>(k)) -= g(coupling_rows_[k]);
    return coupling_multipliers_;
}

template <int NodeSize, bool Symmetric>
bool block_chain_solver<NodeSize, Symmetric>::factorize_coupling_rows(const sparse_matrix& G) {
    coupling_hat_.setZero();
    for (const g_entry& e : coupling_entries_) coupling_hat_(e.row, e.col) = G.valuePtr()[e.value];
    for (const support& s : supports_)
        coupling_hat_.middleCols<NodeSize>(NodeSize * s.node) =
            (coupling_hat_.middleCols<NodeSize>(NodeSize * s.node) * s.rotation).eval();
    coupling_free_ = coupling_hat_;
    for (const support& s : supports_)
        coupling_free_.middleCols(NodeSize * s.node, static_cast<Eigen::Index>(s.rows.size())).setZero();
    for (Eigen::Index k = 0; k < coupling_free_.rows(); ++k) {
        auto column = coupling_solutions_.col(k);
        column = coupling_free_.row(k).transpose();
        solve_reduced(column);
    }
    coupling_schur_.compute(coupling_free_ * coupling_solutions_);
    return coupling_schur_.rcond() > 1e-14;
}

/// The planar cable's chain of 4 x 4 node blocks.
using chain_solver = block_chain_solver<4>;
/// The spatial cable's chain of 6 x 6 node blocks (docs/SPATIAL.md).
using spatial_chain_solver = block_chain_solver<6>;
/// The non-symmetric variants (block LU; the file comment).
using chain_lu_solver = block_chain_solver<4, false>;
using spatial_chain_lu_solver = block_chain_solver<6, false>;

// Code linked to aancf_instances (the tests and programs of this project) uses the compiled solvers
// (instances/chain_solver.cpp) instead of instantiating them in every file; see cable_problem.hpp.
#ifdef AANCF_COMPILED_INSTANCES
extern template class block_chain_solver<4>;
extern template class block_chain_solver<6>;
extern template class block_chain_solver<4, false>;
extern template class block_chain_solver<6, false>;
#endif

}  // namespace aancf

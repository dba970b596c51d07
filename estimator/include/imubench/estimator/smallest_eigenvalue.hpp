#pragma once
// The smallest eigenvalue of a symmetric positive semi-definite 4x4 matrix that only grows (the
// EKF's direction information gains a PSD term per update), found from a lower bound: the value
// of the matrix before it grew. Newton's method on p(l) = det(M - l I): left of the smallest root
// p is positive, decreasing and convex, so the iterates climb to the smallest eigenvalue without
// overshooting it, and a warm start needs two to four steps where a general eigensolver costs
// thousands of instructions. Each step takes p'/p = -tr((M - l I)^-1) from an LDL^T
// factorisation of M - l I, not from the characteristic polynomial's coefficients: those lose
// every digit of eigenvalues far below the trace (a rest, a circle of directions). Accuracy:
// about 1e-15 of the trace, that of a backward-stable eigensolver (tests/unit/mag_ekf_structure_test.cpp).

#include <Eigen/Core>
#include <algorithm>

namespace imubench {

/// lambda_min(M) for symmetric PSD M, given lower_bound <= lambda_min(M) (e.g. lambda_min of M
/// before a PSD term was added; 0 always works, only more slowly). Returns a value >= lower_bound.
inline double smallestEigenvalueAbove(const Eigen::Matrix4d& M, double lower_bound) {
  const double tolerance = 1e-15 * M.trace();
  double l = std::max(lower_bound, 0.0);
  for (int it = 0; it < 100; ++it) {
    // A = M - l I = L D L^T (unit lower L); positive pivots while l is below lambda_min
    double L[4][4], d[4];  // only the entries below the diagonal are read, each after it is set
    for (int j = 0; j < 4; ++j) {
      double dj = M(j, j) - l;
      for (int k = 0; k < j; ++k) dj -= L[j][k] * L[j][k] * d[k];
      if (!(dj > 0.0)) return l;  // at the root, to rounding
      d[j] = dj;
      for (int i = j + 1; i < 4; ++i) {
        double a = M(i, j);
        for (int k = 0; k < j; ++k) a -= L[i][k] * L[j][k] * d[k];
        L[i][j] = a / dj;
      }
    }
    // tr(A^-1) = sum_i |row i of L^-1|^2 / d_i, with X = L^-1 unit lower triangular
    double trace_inverse = 0.0;
    double X[4][4];  // likewise, and the diagonal
    for (int i = 0; i < 4; ++i) {
      X[i][i] = 1.0;
      double row = 1.0;
      for (int j = 0; j < i; ++j) {
        double x = 0.0;
        for (int k = j; k < i; ++k) x -= L[i][k] * X[k][j];
        X[i][j] = x;
        row += x * x;
      }
      trace_inverse += row / d[i];
    }
    const double step = 1.0 / trace_inverse;  // Newton: -p / p' = 1 / tr(A^-1)
    l += step;
    if (!(step > tolerance)) break;
  }
  return l;
}

}  // namespace imubench

// The dense linear algebra the unit tests check results with, on dynamic-size matrices and compiled
// once (linalg.cpp): Eigen's decompositions, instantiated for each fixed size in each test file,
// were most of the unit tests' compile time. Fixed-size arguments convert on the call.
#pragma once

#include <Eigen/Core>

namespace fcs::test {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a);
// The eigenvalues of a symmetric matrix (its lower triangle is read), ascending.
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& a);
// The largest real part of the eigenvalues of a.
double spectral_abscissa(const Eigen::MatrixXd& a);
// The largest singular value of a (its 2-norm).
double operator_norm(const Eigen::MatrixXd& a);
// The matrix exponential exp(a) (Eigen's Pade approximant with scaling and squaring).
Eigen::MatrixXd expm(const Eigen::MatrixXd& a);
// x with a x = b, by LU with full pivoting.
Eigen::MatrixXd solve(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
Eigen::MatrixXd inverse(const Eigen::MatrixXd& a);
int rank(const Eigen::MatrixXd& a);
// An orthonormal basis of the null space of a (a has full row rank), from an SVD.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& a);

}  // namespace fcs::test

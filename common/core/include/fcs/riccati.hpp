// Continuous algebraic Riccati equation A^T X + X A - X G X + Q = 0, solved by SLICOT SB02MD
// (Schur vectors of the Hamiltonian, stable invariant subspace).
#pragma once

#include <Eigen/Dense>

namespace fcs {

struct RiccatiSolution {
  Eigen::MatrixXd X;
  double rcond = 0.0;              // SB02MD's estimate of the reciprocal condition number
  double relative_residual = 0.0;  // ||A^T X + X A - X G X + Q||_F / (||A^T X||_F + ||X A||_F + ||X G X||_F + ||Q||_F)
};

// Throws std::runtime_error naming SB02MD's INFO code if it fails. G and Q must be symmetric.
RiccatiSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q);

// Same residual measure as above, for any candidate X.
double care_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& X);

}  // namespace fcs

#include "linalg.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace fcs::test {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a) { return Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues(); }

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& a) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
}

double spectral_abscissa(const Eigen::MatrixXd& a) { return eigenvalues(a).real().maxCoeff(); }

double operator_norm(const Eigen::MatrixXd& a) { return a.operatorNorm(); }

Eigen::MatrixXd expm(const Eigen::MatrixXd& a) { return a.exp(); }

Eigen::MatrixXd solve(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return a.fullPivLu().solve(b); }

Eigen::MatrixXd inverse(const Eigen::MatrixXd& a) { return a.fullPivLu().inverse(); }

int rank(const Eigen::MatrixXd& a) { return static_cast<int>(a.fullPivLu().rank()); }

Eigen::MatrixXd null_space(const Eigen::MatrixXd& a) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(a.cols() - a.rows());
}

}  // namespace fcs::test

#include "fcs/riccati.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

// SLICOT SB02MD (Fortran 77). gfortran passes the length of each CHARACTER argument as a hidden
// trailing size_t, in argument order.
extern "C" void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal, const char* sort,
                        const int* n, double* a, const int* lda, double* g, const int* ldg, double* q, const int* ldq,
                        double* rcond, double* wr, double* wi, double* s, const int* lds, double* u, const int* ldu,
                        int* iwork, double* dwork, const int* ldwork, int* bwork, int* info, std::size_t, std::size_t,
                        std::size_t, std::size_t, std::size_t);

namespace fcs {

double care_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd AtX = A.transpose() * X;
  const Eigen::MatrixXd XA = X * A;
  const Eigen::MatrixXd XGX = X * G * X;
  const double scale = AtX.norm() + XA.norm() + XGX.norm() + Q.norm();
  const double res = (AtX + XA - XGX + Q).norm();
  return scale > 0.0 ? res / scale : res;
}

RiccatiSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || G.rows() != n || G.cols() != n || Q.rows() != n || Q.cols() != n) {
    throw std::invalid_argument("solve_care: A, G and Q must be square and of the same size");
  }
  Eigen::MatrixXd a = A, g = G, q = Q;  // column-major, as Fortran expects
  const int n2 = 2 * n;
  std::vector<double> wr(static_cast<std::size_t>(n2)), wi(static_cast<std::size_t>(n2));
  Eigen::MatrixXd s(n2, n2), u(n2, n2);
  const int ldwork = std::max(2, 6 * n) * 4;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> iwork(static_cast<std::size_t>(n2)), bwork(static_cast<std::size_t>(n2));
  double rcond = 0.0;
  int info = 0;
  // DICO='C' continuous, HINV='D' (direct Hamiltonian), UPLO='U', SCAL='G' (general scaling),
  // SORT='S' (stable eigenvalues first -> the stabilising solution).
  sb02md_("C", "D", "U", "G", "S", &n, a.data(), &n, g.data(), &n, q.data(), &n, &rcond, wr.data(), wi.data(), s.data(),
          &n2, u.data(), &n2, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info != 0) {
    throw std::runtime_error("SLICOT SB02MD failed to solve the Riccati equation (INFO = " + std::to_string(info) +
                             "; 1: singular Hamiltonian, 2: Schur reduction failed, 3: reordering failed, 4: wrong "
                             "number of stable eigenvalues, 5: singular U11)");
  }
  RiccatiSolution sol;
  // Q holds X on exit; symmetrise away round-off.
  sol.X = 0.5 * (q + q.transpose());
  sol.rcond = rcond;
  sol.relative_residual = care_relative_residual(A, G, Q, sol.X);
  return sol;
}

}  // namespace fcs

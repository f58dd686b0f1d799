// LAMBDA: LtDL factorisation, integer decorrelation (reduction), MLAMBDA search
// (Teunissen 1995; de Jonge & Tiberius 1996; Chang, Yang & Zhou 2005). docs/gnss.md §5.
#include "dgpos/gnss/lambda.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

namespace dgpos::gnss {
namespace {

double Sgn(double y) { return y <= 0.0 ? -1.0 : 1.0; }

// Integer Gauss transformation zeroing L(i,j) as far as an integer can (i > j).
void Gauss(Eigen::MatrixXd& L, Eigen::MatrixXd& Z, int i, int j) {
  const int n = static_cast<int>(L.rows());
  const double mu = std::round(L(i, j));
  if (mu == 0.0) return;
  for (int k = i; k < n; ++k) L(k, j) -= mu * L(k, i);
  for (int k = 0; k < n; ++k) Z(k, j) -= mu * Z(k, i);
}

// Swap of j and j+1 with the update of L and D (del = new D(j+1)).
void Permute(Eigen::MatrixXd& L, Eigen::VectorXd& d, int j, double del, Eigen::MatrixXd& Z) {
  const int n = static_cast<int>(L.rows());
  const double eta = d(j) / del;
  const double lam = d(j + 1) * L(j + 1, j) / del;
  d(j) = eta * d(j + 1);
  d(j + 1) = del;
  for (int k = 0; k < j; ++k) {
    const double a0 = L(j, k), a1 = L(j + 1, k);
    L(j, k) = -L(j + 1, j) * a0 + a1;
    L(j + 1, k) = eta * a0 + lam * a1;
  }
  L(j + 1, j) = lam;
  for (int k = j + 2; k < n; ++k) std::swap(L(k, j), L(k, j + 1));
  for (int k = 0; k < n; ++k) std::swap(Z(k, j), Z(k, j + 1));
}

void Reduce(Eigen::MatrixXd& L, Eigen::VectorXd& d, Eigen::MatrixXd& Z) {
  const int n = static_cast<int>(L.rows());
  int j = n - 2, k = n - 2;
  while (j >= 0) {
    if (j <= k)
      for (int i = j + 1; i < n; ++i) Gauss(L, Z, i, j);
    const double del = d(j) + L(j + 1, j) * L(j + 1, j) * d(j + 1);
    if (del + 1e-6 < d(j + 1)) {
      Permute(L, d, j, del, Z);
      k = j;
      j = n - 2;
    } else {
      --j;
    }
  }
}

// Depth-first search of the m best integer vectors of the decorrelated problem.
void Search(const Eigen::MatrixXd& L, const Eigen::VectorXd& d, const Eigen::VectorXd& zs, int m,
            Eigen::MatrixXd* zn, Eigen::VectorXd* s) {
  const int n = static_cast<int>(L.rows());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd dist(n), zb(n), z(n), step(n);
  zn->setZero(n, m);
  s->setZero(m);
  int k = n - 1, nn = 0, imax = 0;
  double maxdist = std::numeric_limits<double>::infinity();
  dist(k) = 0.0;
  zb(k) = zs(k);
  z(k) = std::round(zb(k));
  double y = zb(k) - z(k);
  step(k) = Sgn(y);
  for (long iter = 0; iter < 100000000L; ++iter) {
    const double newdist = dist(k) + y * y / d(k);
    if (newdist < maxdist) {
      if (k != 0) {
        --k;
        dist(k) = newdist;
        for (int i = 0; i <= k; ++i) S(k, i) = S(k + 1, i) + (z(k + 1) - zb(k + 1)) * L(k + 1, i);
        zb(k) = zs(k) + S(k, k);
        z(k) = std::round(zb(k));
        y = zb(k) - z(k);
        step(k) = Sgn(y);
      } else {
        if (nn < m) {
          if (nn == 0 || newdist > (*s)(imax)) imax = nn;
          zn->col(nn) = z;
          (*s)(nn++) = newdist;
          if (nn == m) maxdist = (*s)(imax);  // ellipsoid shrinks once m candidates exist
        } else {
          if (newdist < (*s)(imax)) {
            zn->col(imax) = z;
            (*s)(imax) = newdist;
            for (int i = imax = 0; i < m; ++i)
              if ((*s)(imax) < (*s)(i)) imax = i;
          }
          maxdist = (*s)(imax);
        }
        z(0) += step(0);
        y = zb(0) - z(0);
        step(0) = -step(0) - Sgn(step(0));
      }
    } else {
      if (k == n - 1) break;
      ++k;
      z(k) += step(k);
      y = zb(k) - z(k);
      step(k) = -step(k) - Sgn(step(k));
    }
  }
}

}  // namespace

bool LtdlDecomposition(const Eigen::MatrixXd& Q, Eigen::MatrixXd* L_out, Eigen::VectorXd* d_out) {
  const int n = static_cast<int>(Q.rows());
  Eigen::MatrixXd A = Q;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd d(n);
  for (int i = n - 1; i >= 0; --i) {
    d(i) = A(i, i);
    if (!(d(i) > 0.0) || !std::isfinite(d(i))) return false;
    const double a = std::sqrt(d(i));
    for (int j = 0; j <= i; ++j) L(i, j) = A(i, j) / a;
    for (int j = 0; j < i; ++j)
      for (int k = 0; k <= j; ++k) A(j, k) -= L(i, k) * L(i, j);
    for (int j = 0; j <= i; ++j) L(i, j) /= L(i, i);
  }
  *L_out = L;
  *d_out = d;
  return true;
}

Result<LambdaResult> Lambda(const Eigen::VectorXd& a_float, const Eigen::MatrixXd& Q_a, int m) {
  const int n = static_cast<int>(a_float.size());
  if (n < 1) return Error{"", 0, "float", "no ambiguities"};
  if (Q_a.rows() != n || Q_a.cols() != n) return Error{"", 0, "Q", "size differs from the float vector's"};
  if (m < 1) return Error{"", 0, "candidates", "must be >= 1"};
  if (!a_float.allFinite() || !Q_a.allFinite()) return Error{"", 0, "Q", "non-finite value"};
  if ((Q_a - Q_a.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + Q_a.cwiseAbs().maxCoeff()))
    return Error{"", 0, "Q", "not symmetric"};
  Eigen::MatrixXd L;
  Eigen::VectorXd d;
  if (!LtdlDecomposition(Q_a, &L, &d)) return Error{"", 0, "Q", "not positive definite"};
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
  Reduce(L, d, Z);
  // Shift to keep the search near zero (integer offset is exact).
  const Eigen::VectorXd zs_full = Z.transpose() * a_float;
  Eigen::MatrixXd zn;
  Eigen::VectorXd s;
  Search(L, d, zs_full, m, &zn, &s);
  std::vector<int> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return s(a) < s(b); });
  const Eigen::MatrixXd Zit = Z.transpose().inverse();
  LambdaResult r;
  r.Z = Z;
  for (int i : order) {
    Eigen::VectorXd a = Zit * zn.col(i);
    for (int k = 0; k < n; ++k) a(k) = std::round(a(k));  // Z is unimodular: exact integers
    r.candidates.push_back(a);
    r.sqnorm.push_back(s(i));
  }
  return r;
}

double RatioTestValue(const LambdaResult& r) {
  if (r.sqnorm.size() < 2) return 0.0;
  if (r.sqnorm[0] <= 0.0) return 999.9;
  return std::min(999.9, r.sqnorm[1] / r.sqnorm[0]);
}

}  // namespace dgpos::gnss

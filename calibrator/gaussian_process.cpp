#include "gaussian_process.hpp"
#include "nlopt_objective.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

namespace soilunit::calibrator {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

double matern52(double r) {
  const double s = std::sqrt(5.0) * r;
  return (1 + s + s * s / 3) * std::exp(-s);
}

struct Hyper {
  Eigen::VectorXd length;
  double signal_sd, noise_sd;
};

/// theta = (log length_1..d, log signal_sd, log noise_sd).
Hyper unpack(const std::vector<double>& theta, Eigen::Index d) {
  Hyper h{Eigen::VectorXd(d), std::exp(theta[std::size_t(d)]), std::exp(theta[std::size_t(d) + 1])};
  for (Eigen::Index k = 0; k < d; ++k) h.length[k] = std::exp(theta[std::size_t(k)]);
  return h;
}

Eigen::MatrixXd covariance(const Eigen::MatrixXd& x, const Hyper& h) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      const double r = ((x.row(i) - x.row(j)).transpose().cwiseQuotient(h.length)).norm();
      k(i, j) = k(j, i) = h.signal_sd * h.signal_sd * matern52(r);
    }
  // The noise, plus a jitter that keeps K positive definite when samples repeat.
  k.diagonal().array() += h.noise_sd * h.noise_sd + 1e-10;
  return k;
}

/// Minus the log marginal likelihood of standardised y (R&W Eqn 2.30); +inf
/// where K is not positive definite.
double negative_log_likelihood(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Hyper& h) {
  Eigen::LLT<Eigen::MatrixXd> llt(covariance(x, h));
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd alpha = llt.solve(y);
  const double log_det_half = llt.matrixLLT().diagonal().array().log().sum();
  return 0.5 * y.dot(alpha) + log_det_half + 0.5 * double(y.size()) * kLog2Pi;
}

}  // namespace

GaussianProcess GaussianProcess::fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index n = x.rows(), d = x.cols();
  if (n < 2 || y.size() != n) throw std::invalid_argument("a Gaussian process needs at least two samples");
  GaussianProcess gp;
  gp.x_ = x;
  gp.y_mean_ = y.mean();
  gp.y_scale_ = std::sqrt((y.array() - gp.y_mean_).square().sum() / double(n - 1));
  if (!(gp.y_scale_ > 0)) throw std::invalid_argument("a Gaussian process needs a response that varies");
  const Eigen::VectorXd ys = (y.array() - gp.y_mean_) / gp.y_scale_;

  // Bounds: length scales from 1/50 of the sampled box to 20 boxes (flat),
  // signal 0.05-20 standard deviations, noise 1e-3-2.
  const std::size_t m = std::size_t(d) + 2;
  std::vector<double> lower(m), upper(m);
  for (std::size_t k = 0; k < std::size_t(d); ++k) lower[k] = std::log(0.02), upper[k] = std::log(20.0);
  lower[m - 2] = std::log(0.05), upper[m - 2] = std::log(20.0);
  lower[m - 1] = std::log(1e-3), upper[m - 1] = std::log(2.0);

  Objective objective = [&](const std::vector<double>& theta) {
    const double v = negative_log_likelihood(x, ys, unpack(theta, d));
    return std::isfinite(v) ? v : 1e300;
  };
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_theta;
  // Fixed starts (short, medium and long length scales): deterministic, and
  // enough to leave the shallow local optima a few dozen samples have.
  for (double start_length : {0.2, 0.5, 1.5}) {
    std::vector<double> theta(m, std::log(start_length));
    theta[m - 2] = 0.0, theta[m - 1] = std::log(0.2);
    nlopt::opt opt(nlopt::LN_BOBYQA, unsigned(m));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_maxeval(400);
    opt.set_xtol_rel(1e-4);
    set_min_objective(opt, objective);
    double value = 0;
    try {
      opt.optimize(theta, value);
    } catch (const nlopt::roundoff_limited&) {
      value = objective(theta);
    }
    if (value < best) best = value, best_theta = theta;
  }
  const Hyper h = unpack(best_theta, d);
  gp.length_ = h.length, gp.signal_sd_ = h.signal_sd, gp.noise_sd_ = h.noise_sd;
  gp.llt_.compute(covariance(x, h));
  gp.alpha_ = gp.llt_.solve(ys);
  gp.log_likelihood_ = -best;
  return gp;
}

double GaussianProcess::kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  return signal_sd_ * signal_sd_ * matern52((a - b).cwiseQuotient(length_).norm());
}

GaussianPrediction GaussianProcess::predict(const Eigen::VectorXd& x) const {
  Eigen::VectorXd k(x_.rows());
  for (Eigen::Index i = 0; i < x_.rows(); ++i) k[i] = kernel(x_.row(i).transpose(), x);
  const double mean = k.dot(alpha_);
  const Eigen::VectorXd v = llt_.matrixL().solve(k);
  const double variance = std::max(0.0, signal_sd_ * signal_sd_ - v.squaredNorm());
  return {y_mean_ + y_scale_ * mean, y_scale_ * std::sqrt(variance)};
}

}  // namespace soilunit::calibrator

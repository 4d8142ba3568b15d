// Gaussian-process regression on Eigen: the library's surrogate of one
// macroscopic property (phi_peak, D_rel) against the micro parameters
// (suggest.hpp). Rasmussen & Williams (2006), Algorithm 2.1, with a
// Matérn 5/2 kernel with one length scale per input (a granular response is
// continuous but not smooth to all orders) and a noise term that takes the
// seed-to-seed scatter of single specimens.
//
// Inputs are scaled to [0, 1] by the caller; outputs are standardised here.
// Hyperparameters maximise the log marginal likelihood (NLopt LN_BOBYQA from
// fixed starts: the same samples always give the same model).
#pragma once

#include <Eigen/Dense>

namespace soilunit::calibrator {

struct GaussianPrediction {
  double mean = 0;
  double sd = 0;  ///< of the latent mean response (the model's uncertainty), without the noise
};

class GaussianProcess {
 public:
  /// Fits to n samples: rows of x (n x d, scaled to [0, 1]) and y (n).
  /// Needs n >= 2 and a y that is not constant.
  static GaussianProcess fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

  GaussianPrediction predict(const Eigen::VectorXd& x) const;

  /// Standard deviation of one sample about the mean response (seed scatter), in y's units.
  double noise_sd() const { return noise_sd_ * y_scale_; }
  /// Length scales, one per input, in the scaled [0, 1] units.
  const Eigen::VectorXd& length_scales() const { return length_; }
  double log_marginal_likelihood() const { return log_likelihood_; }
  std::size_t samples() const { return std::size_t(x_.rows()); }

 private:
  double kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;

  Eigen::MatrixXd x_;
  Eigen::VectorXd alpha_;            ///< K^-1 (y - mean), standardised
  Eigen::LLT<Eigen::MatrixXd> llt_;  ///< of K + noise^2 I
  Eigen::VectorXd length_;
  double signal_sd_ = 1, noise_sd_ = 0.1;  ///< standardised units
  double y_mean_ = 0, y_scale_ = 1;
  double log_likelihood_ = 0;
};

}  // namespace soilunit::calibrator

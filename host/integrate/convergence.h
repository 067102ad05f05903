// Statistics of secondary estimates (the paper's sec. 4.2): relative error and relative variance per instance,
// averaged over instances, and least-squares convergence slopes on log-log axes.
#pragma once

#include <vector>

namespace stochspec {

struct EstimateSummary {
  double relError = 0;          // mean over instances of (mean of estimates / analytic − 1)
  double relErrorSe = 0;        // its standard error (from the spread of all estimates, instances pooled)
  double relVariance = 0;       // mean over instances of (variance of estimates / mean²), unbiased variance
  double relVarianceLogSe = 0;  // standard error of log(relVariance) from the estimates' fourth moments
  double meanError = 0;         // mean over instances and realizations of (estimate − analytic)
  double meanErrorSe = 0;       // its standard error
};

// estimates[r] for r < references.size()·m; instance i holds estimates [i·m, (i + 1)·m).
EstimateSummary summarizeEstimates(const std::vector<double>& estimates, int m, const std::vector<double>& references);

struct SlopeFit {
  double slope = 0, slopeSe = 0, intercept = 0;
};

// Least squares of log y on log x. With `logSe` (standard errors of log y), weighted, and the slope's standard
// error from those weights, scaled up by √(χ²/(n − 2)) when the points scatter more than their errors say (a
// rate that is not one power law); without, ordinary least squares with the error from the residuals.
SlopeFit fitLogLog(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& logSe = {});

}  // namespace stochspec

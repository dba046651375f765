// Distribution quantiles for the global test and the w-test (Koch 1999, §4.3; Teunissen,
// Testing Theory, 2000).
#pragma once

#include <vector>

namespace geotraj::adjust {

// The p-quantile of the standard normal distribution (0 < p < 1).
double normal_quantile(double p);

// The p-quantile of the chi-square distribution with dof degrees of freedom, by the
// Wilson-Hilferty approximation (relative error below 1e-3 for dof >= 10; exact enough for
// the acceptance interval of the global test).
double chi2_quantile(double p, double dof);

// The factor by which a model's variances fall short of what its test statistics show: the
// median of the statistics, each divided by its distribution's median, at least 1 (1 for none).
// The median is what a minority of outliers cannot move (Huber 1981 §5.1, the MAD's principle), so a
// test at this scale times its critical value rejects blunders, not the misfit of a model too
// tight for the data.
double median_test_scale(std::vector<double> ratios_to_median);

} // namespace geotraj::adjust

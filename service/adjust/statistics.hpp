// Distribution quantiles for the global test and the w-test (Koch 1999, §4.3; Teunissen,
// Testing Theory, 2000).
#pragma once

namespace geotraj::adjust {

// The p-quantile of the standard normal distribution (0 < p < 1).
double normal_quantile(double p);

// The p-quantile of the chi-square distribution with dof degrees of freedom, by the
// Wilson-Hilferty approximation (relative error below 1e-3 for dof >= 10; exact enough for
// the acceptance interval of the global test).
double chi2_quantile(double p, double dof);

} // namespace geotraj::adjust

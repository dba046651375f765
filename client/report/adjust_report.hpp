// What `geotraj adjust` prints: the summary of an adjustment as text or as one JSON object.
#pragma once

#include "client/trajectory/truth_comparison.hpp"
#include "service/adjust/adjust_config.hpp"
#include "service/adjust/result.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace geotraj::client {

// Iterations, convergence, sigma0 and the global test, DGPS residuals, rejected epochs,
// the estimated sensor errors (and lever arm) with std, and the processing time.
std::string format_adjust_summary(const adjust::AdjustResult &result, const adjust::AdjustConfig &config);

// The same as JSON; parameters carry SI and display units.
nlohmann::ordered_json adjust_summary_json(const adjust::AdjustResult &result, const adjust::AdjustConfig &config);

nlohmann::ordered_json truth_comparison_json(const TruthComparison &c);

} // namespace geotraj::client

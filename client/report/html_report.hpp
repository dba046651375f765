// The document of `geotraj report`: one self-contained HTML page (inline CSS and SVG, no
// scripts, no external references) with the solution summary as tables and the plots of
// the trajectory, its standard deviations, the DGPS residuals and the sensor errors.
#pragma once

#include "client/report/report_data.hpp"

#include <string>

namespace geotraj::client {

// Every text taken from the data (mission and platform names, messages) is escaped.
std::string render_html_report(const ReportData &data);

} // namespace geotraj::client

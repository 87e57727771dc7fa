#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vtrb::scenarios {

/// What `vtrbench report` makes a report of.
struct ReportRequest {
  /// The output directory of `vtrbench run` (summary.json), `vtrbench sweep` (sweep.json) or
  /// `vtrbench compare` (compare.json).
  std::filesystem::path results;
  std::filesystem::path out_html;  ///< empty: results/report.html
  /// The interpreter with matplotlib (Debian's python3-matplotlib); $VTRB_PYTHON overrides it.
  std::string python = "/usr/bin/python3";
};

/// The files a report wrote.
struct ReportResult {
  std::filesystem::path html;                  ///< self-contained: every figure embedded
  std::vector<std::filesystem::path> figures;  ///< the plots as PNG files (results/report/)
};

/// Writes a self-contained HTML report with plots (inliers per repeat time with the 6-inlier
/// line, path-tracking error along the path and RMSE per repeat, a top-down map of the taught path
/// and the repeats, the localization-failure table, camera image strips, controller-tuning tables
/// and plots for sweeps over controller fields, the offline comparison table) and the plots as PNG
/// files. Every file is written to a temporary name and renamed. Throws vtrb::InputError when
/// `results` holds no results, std::runtime_error when the plotting script fails.
ReportResult RunReport(const ReportRequest& request);

}  // namespace vtrb::scenarios

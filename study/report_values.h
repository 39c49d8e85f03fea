// What the figures (figures.cpp), summary.json (summary_json.cpp) and index.html
// (report_page.cpp) of a finished study derive alike from its results. Internal
// to those three files.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/arches.h"
#include "study/pipeline.h"

namespace silo::study {

// The fraction of disks in arches of each packing, in order.
std::vector<double> arch_fractions(const std::vector<analysis::Arch_summary>& summaries);

// The SEM of observable `k` of the stored deposits corrected for the correlation of
// a chain (NaN if not analysed); `naive` for plain deposits (no chains).
double corrected_sem(const Amplitude_results& amplitude, std::size_t k, double naive);

// `value` with `digits` significant digits (an ostream's default notation); "&ndash;"
// (an HTML dash) when it is not finite.
std::string short_number(double value, int digits = 4);

}  // namespace silo::study

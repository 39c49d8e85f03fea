#include "study/report_values.h"

#include <cmath>
#include <sstream>

namespace silo::study {

std::vector<double> arch_fractions(const std::vector<analysis::Arch_summary>& summaries) {
  std::vector<double> f;
  for (const auto& s : summaries) f.push_back(s.fraction_in_arches);
  return f;
}

double corrected_sem(const Amplitude_results& a, std::size_t k, double naive) {
  if (!a.statistics.computed) return naive;
  if (k >= a.statistics.observables.size() || !a.statistics.observables[k].analysed) return NAN;
  return a.statistics.observables[k].stats.sem_corrected;
}

std::string short_number(double v, int digits) {
  if (!std::isfinite(v)) return "&ndash;";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace silo::study

#include "study/labels.h"

#include "core/format.h"

namespace silo::study {

std::string amplitude_name(double amplitude) { return amplitude > 0 ? "A = " + format_double(amplitude) : "deposits"; }

std::string amplitude_stem(double amplitude) { return amplitude > 0 ? "A" + format_double(amplitude) : "deposits"; }

}  // namespace silo::study

#include "study/labels.h"

#include "core/format.h"

namespace silo::study {

std::string amplitude_name(double amplitude) { return "A = " + format_double(amplitude); }

std::string amplitude_stem(double amplitude) { return "A" + format_double(amplitude); }

}  // namespace silo::study

#include "study/labels.h"

#include "core/io/atomic_file.h"

namespace silo::study {

std::string amplitude_name(double amplitude) {
  return amplitude > 0 ? "A = " + io::format_double(amplitude) : "deposits";
}

std::string amplitude_stem(double amplitude) {
  return amplitude > 0 ? "A" + io::format_double(amplitude) : "deposits";
}

}  // namespace silo::study

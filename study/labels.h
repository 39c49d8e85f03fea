// How a study names a tap amplitude: in titles, legends and messages
// ("A = 1.5") and in file and folder names ("A1.5"). The number is the
// shortest text that reads back as the same double (format_double).
#pragma once
#include <string>

namespace silo::study {

std::string amplitude_name(double amplitude);
std::string amplitude_stem(double amplitude);

}  // namespace silo::study

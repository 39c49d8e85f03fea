#include "analysis/clogging.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace silo::analysis {

namespace {

struct Point2 {
  double x, y;
};

// Where support s of disk i touches or centres, as seen from i (periodic: the nearest image).
Point2 neighbour_point(const Packing& p, std::size_t i, Support s) {
  if (s == support_left) return {0.0, p.y[i]};
  if (s == support_right) return {p.container.width, p.y[i]};
  const auto k = static_cast<std::size_t>(s);
  return {p.container.nearest_image_x(p.x[k], p.x[i]), p.y[k]};
}

double angle_at(Point2 c, Point2 left, Point2 right) {
  const double a = std::atan2(left.y - c.y, left.x - c.x);
  const double b = std::atan2(right.y - c.y, right.x - c.x);
  double phi = (b - a) * (180.0 / M_PI);
  phi = std::fmod(phi, 360.0);
  if (phi < 0) phi += 360.0;
  return phi;
}

}  // namespace

std::vector<double> arch_angles(const Packing& p, const Arch& arch) {
  const std::size_t m = arch.disks.size();
  std::vector<double> angles;
  if (m == 0) return angles;
  angles.reserve(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = arch.disks[k];
    const Point2 c{p.x[i], p.y[i]};
    Point2 left{}, right{};
    if (k > 0) {
      const std::size_t j = arch.disks[k - 1];
      left = {p.container.nearest_image_x(p.x[j], p.x[i]), p.y[j]};
    } else {
      const Support s = lateral_supports(p, i).left;
      if (s == support_none) return {};  // an end without a support: no angle can be given
      left = neighbour_point(p, i, s);
    }
    if (k + 1 < m) {
      const std::size_t j = arch.disks[k + 1];
      right = {p.container.nearest_image_x(p.x[j], p.x[i]), p.y[j]};
    } else {
      const Support s = lateral_supports(p, i).right;
      if (s == support_none) return {};
      right = neighbour_point(p, i, s);
    }
    angles.push_back(angle_at(c, left, right));
  }
  return angles;
}

Arch_geometry arch_geometry(const Packing& p, const Arch& arch) {
  Arch_geometry g;
  g.disks = arch.size();
  g.span = arch.span();
  g.height = arch.height();
  const std::vector<double> angles = arch_angles(p, arch);
  if (!angles.empty()) g.max_angle = *std::max_element(angles.begin(), angles.end());
  return g;
}

Arch_geometry blocking_arch_geometry(const Packing& p) {
  const Arch_report report = analyse_arches(p);
  if (!report.blocking) return {};
  return arch_geometry(p, report.arches[*report.blocking]);
}

}  // namespace silo::analysis

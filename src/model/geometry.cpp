#include "rameno/model/geometry.hpp"

#include <stdexcept>
#include <string>

namespace rameno::model {

SkeletonGeometry geometry_of(const Skeleton& skeleton) {
  SkeletonGeometry g;
  for (const auto& j : skeleton.joints()) {
    g.centers.push_back(j.center);
    g.limit_orientations.push_back(j.limit_orientation);
  }
  for (const auto& x : skeleton.sites()) g.site_positions.push_back(x.position);
  for (const auto& s : skeleton.segments()) {
    g.centers_of_mass.push_back(s.center_of_mass);
    g.masses.push_back(s.mass);
  }
  return g;
}

Skeleton with_geometry(const Skeleton& base, const SkeletonGeometry& g, HumanoidInfo info) {
  if (g.centers.size() != base.joint_count() || g.limit_orientations.size() != base.joint_count() ||
      g.site_positions.size() != base.site_count() || g.centers_of_mass.size() != base.segments().size() ||
      g.masses.size() != base.segments().size())
    throw std::invalid_argument("with_geometry: the geometry is not that of skeleton \"" + base.info().name + "\"");
  for (const auto& e : g.extra_sites)
    if (e.joint.value < 0 || static_cast<std::size_t>(e.joint.value) >= base.joint_count())
      throw std::invalid_argument("with_geometry: extra site \"" + e.name + "\" names no joint of the skeleton");
  // The builder links by name, so each element is added under its base parent's name; the base is
  // already in pre-order, so the result keeps every index.
  SkeletonBuilder b;
  b.info(std::move(info));
  for (std::size_t i = 0; i < base.joint_count(); ++i) {
    Joint j = base.joints()[i];
    j.center = g.centers[i];
    j.limit_orientation = g.limit_orientations[i];
    if (j.parent) b.add_joint(std::move(j), std::string_view(base.joint(*base.joints()[i].parent).name));
    else b.add_joint(std::move(j));
  }
  for (std::size_t i = 0; i < base.segments().size(); ++i) {
    Segment seg = base.segments()[i];
    seg.center_of_mass = g.centers_of_mass[i];
    seg.mass = g.masses[i];
    b.add_segment(std::move(seg), base.joint(base.segments()[i].joint).name);
  }
  for (std::size_t i = 0; i < base.sites().size(); ++i) {
    Site site = base.sites()[i];
    site.position = g.site_positions[i];
    b.add_site(std::move(site), base.joint(base.sites()[i].joint).name);
  }
  for (const auto& e : g.extra_sites) b.add_site(e, base.joint(e.joint).name);
  return std::move(b).build();
}

}  // namespace rameno::model

#pragma once
// Internal to the X3D and VRML writers (hanim_x3d.cpp, motion_x3d.cpp); not part of the public API:
// what each joint of a skeleton holds, in the canonical order of hanim.hpp (segments, then the
// Sites on each segment; Sites carried by the joint directly).

#include <cstddef>
#include <vector>

#include "rameno/model/skeleton.hpp"

namespace rameno::io {

struct JointContents {
  std::vector<std::vector<std::size_t>> segments;       ///< by joint: indices of its segments
  std::vector<std::vector<std::size_t>> direct_sites;   ///< by joint: its Sites on no segment
  std::vector<std::vector<std::size_t>> segment_sites;  ///< by segment: its Sites
};

inline JointContents joint_contents(const model::Skeleton& s) {
  JointContents c{std::vector<std::vector<std::size_t>>(s.joints().size()),
                  std::vector<std::vector<std::size_t>>(s.joints().size()),
                  std::vector<std::vector<std::size_t>>(s.segments().size())};
  const auto& segs = s.segments();
  const auto& sites = s.sites();
  for (std::size_t i = 0; i < segs.size(); ++i) c.segments[static_cast<std::size_t>(segs[i].joint.value)].push_back(i);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    if (sites[i].segment)
      c.segment_sites[static_cast<std::size_t>(sites[i].segment->value)].push_back(i);
    else
      c.direct_sites[static_cast<std::size_t>(sites[i].joint.value)].push_back(i);
  }
  return c;
}

}  // namespace rameno::io

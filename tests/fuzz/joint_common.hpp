#pragma once
// What joint_legacy_fuzz and joint_xml_fuzz do with a parsed joint description: touch every
// number and name, then write it as XML (and as legacy text when it can be), as `rameno` does.
#include "fuzz_common.hpp"
#include "rameno/io/joint_description.hpp"

namespace rameno::fuzz {

inline void touch(const anatomy::JointModelSet& set) {
  sink(set.name + set.description);
  sink(set.limits + 2.0 * set.mirror);
  for (const auto& j : set.joints) {
    sink(j.joint + j.sequence + j.origin + j.comment);
    sink(j.second_swing_flip);
    for (const auto& d : j.dofs) {
      sink(static_cast<double>(d.axis));
      if (d.range) sink(d.range->lower + d.range->upper);
      if (d.static_stiffness) sink(*d.static_stiffness);
      sink(d.meaning + d.stiffness.expression);
      sink(d.stiffness.floor);
      for (const auto& dep : d.stiffness.dependencies) {
        sink(dep.name + dep.source);
        sink(static_cast<double>(dep.controllers.size()));
        for (const auto& k : dep.keys)
          for (const double v : k) sink(v);
        for (const double v : dep.values) sink(v);
      }
    }
  }
  sink(static_cast<double>(io::format_joint_description_xml(set).size()));
  if (!io::legacy_unwritable_reason(set)) sink(static_cast<double>(io::format_joint_description_legacy(set).size()));
}

}  // namespace rameno::fuzz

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
  // Written back in both syntaxes, the set must read again with the same joints (the numbers pass
  // through degrees in text, so they are not compared).
  const auto xml = io::parse_joint_description_xml(io::format_joint_description_xml(set), "again.xml");
  require(xml.ok() && xml->joints.size() == set.joints.size(), "format_joint_description_xml gave XML that does not read back");
  if (!io::legacy_unwritable_reason(set)) {
    const auto legacy = io::parse_joint_description_legacy(io::format_joint_description_legacy(set), "again.txt");
    require(legacy.ok(), "format_joint_description_legacy gave text that does not read back");
  }
}

}  // namespace rameno::fuzz

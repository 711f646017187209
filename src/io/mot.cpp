#include "rameno/io/mot.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rameno/model/animation.hpp"

namespace rameno::io {

std::string_view mot_names_name(MotNames names) { return names == MotNames::mobl_arms ? "mobl-arms" : "rameno"; }

std::optional<MotNames> parse_mot_names(std::string_view text) {
  for (const auto n : {MotNames::rameno, MotNames::mobl_arms})
    if (text == mot_names_name(n)) return n;
  return std::nullopt;
}

std::string format_mot(const model::Skeleton& s, const anatomy::DofModel& dofs, const std::vector<anatomy::DofIndex>& columns,
                       const model::Motion& m, std::span<const double> q, const MotLayout& layout, const std::string& name) {
  m.validate();
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const std::size_t nf = m.frame_count(), nd = dofs.size();
  if (m.joint_count != s.joint_count()) throw std::invalid_argument("format_mot: the motion does not fit the skeleton");
  if (q.size() != nf * nd) throw std::invalid_argument("format_mot: q must hold frames × DOFs angles");
  for (const auto d : columns)
    if (d.value < 0 || static_cast<std::size_t>(d.value) >= nd) throw std::invalid_argument("format_mot: a column is not a DOF");
  if (!layout.dof_names.empty() && layout.dof_names.size() != columns.size())
    throw std::invalid_argument("format_mot: dof_names must name every DOF column");
  for (const auto& col : layout.extra)
    if (col.radians.size() != nf) throw std::invalid_argument("format_mot: column " + col.name + " must hold one value a frame");
  const model::JointId root = s.root();
  const Eigen::Vector3d c = s.joint(root).center;
  std::vector<Eigen::Quaterniond> orientation(nf);
  for (std::size_t f = 0; f < nf; ++f) orientation[f] = (m.root_rotation[f] * m.rotation(f, root)).normalized();
  const auto euler = model::continuous_euler(orientation, math::kZXY);

  std::string out;
  out.reserve(256 + nf * (columns.size() + 7) * 16);
  out += name + "\nversion=1\n";
  out += fmt::format("nRows={}\nnColumns={}\n", nf, columns.size() + layout.extra.size() + 7);
  out += "inDegrees=yes\n\n";
  out += "Units are S.I. units (second, meters, Newtons, ...)\n";
  out += "If the header above contains a line with 'inDegrees', this indicates whether rotational values are in "
         "degrees (yes) or radians (no).\n\n";
  out += "endheader\n";
  out += "time\troot_tx\troot_ty\troot_tz\troot_rz\troot_rx\troot_ry";
  for (const auto& col : layout.extra) out += '\t' + col.name;
  for (std::size_t k = 0; k < columns.size(); ++k)
    out += '\t' + (layout.dof_names.empty() || layout.dof_names[k].empty() ? dofs.label(s, columns[k]) : layout.dof_names[k]);
  out += '\n';
  for (std::size_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d p = m.root_translation[f] + m.root_rotation[f] * c;
    out += fmt::format("{:.8f}\t{:.8f}\t{:.8f}\t{:.8f}\t{:.8f}\t{:.8f}\t{:.8f}", m.times[f], p.x(), p.y(), p.z(),
                       euler[f].x() * kDeg, euler[f].y() * kDeg, euler[f].z() * kDeg);
    for (const auto& col : layout.extra)
      out += std::isfinite(col.radians[f]) ? fmt::format("\t{:.8f}", col.radians[f] * kDeg) : std::string("\tNaN");
    for (const auto d : columns) out += fmt::format("\t{:.8f}", q[f * nd + static_cast<std::size_t>(d.value)] * kDeg);
    out += '\n';
  }
  return out;
}

}  // namespace rameno::io

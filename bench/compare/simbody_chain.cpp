// Simbody's side of bench-compare; compiled without NDEBUG (bench/CMakeLists.txt), as Debian's
// Simbody is, so that its classes have the layout the library was built with.
#include "simbody_chain.hpp"

#include <Simbody.h>

#include <cmath>

namespace rameno_compare {

using namespace SimTK;

struct SimbodyChain::Impl {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  State rest;
  std::unique_ptr<Assembler> assembler;
  Markers* markers = nullptr;  // owned by the assembler
  Array_<Vec3> observations;
  std::size_t n_markers = 0;
};

namespace {

// A rotation whose z axis is `a` (a pin turns about its mobilizer frame's z).
Rotation z_along(const std::array<double, 3>& a) {
  return Rotation(UnitVec3(Vec3(a[0], a[1], a[2])), ZAxis);
}

}  // namespace

SimbodyChain::SimbodyChain(const std::vector<PinJoint>& joints, const std::vector<ChainMarker>& markers, double accuracy)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // Mass is irrelevant to assembly; every body gets the same unit inertia.
  const Body::Rigid body(MassProperties(1.0, Vec3(0), UnitInertia(1.0)));
  std::vector<MobilizedBody> segment;  // the outermost pin's body of each joint: the segment
  for (const PinJoint& j : joints) {
    MobilizedBody parent = j.parent < 0 ? static_cast<MobilizedBody&>(m.matter.Ground()) : segment[static_cast<std::size_t>(j.parent)];
    // The segment frame sits at the joint centre, parallel to model space at rest.
    const Vec3 parent_center = j.parent < 0 ? Vec3(0) : Vec3(joints[static_cast<std::size_t>(j.parent)].center[0],
                                                              joints[static_cast<std::size_t>(j.parent)].center[1],
                                                              joints[static_cast<std::size_t>(j.parent)].center[2]);
    Vec3 offset = Vec3(j.center[0], j.center[1], j.center[2]) - parent_center;
    MobilizedBody current = parent;
    for (const auto& a : j.axes) {
      const Rotation r = z_along(a);
      current = MobilizedBody::Pin(current, Transform(r, offset), body, Transform(r, Vec3(0)));
      offset = Vec3(0);
    }
    segment.push_back(current);
  }
  m.system.realizeTopology();
  m.rest = m.system.getDefaultState();
  m.assembler = std::make_unique<Assembler>(m.system);
  m.assembler->setAccuracy(accuracy);
  m.markers = new Markers();
  for (const ChainMarker& mk : markers)
    m.markers->addMarker(segment[static_cast<std::size_t>(mk.joint)], Vec3(mk.offset[0], mk.offset[1], mk.offset[2]), mk.weight);
  m.assembler->adoptAssemblyGoal(m.markers);
  m.n_markers = markers.size();
  m.observations.resize(static_cast<unsigned>(m.n_markers));
  m.assembler->initialize(m.rest);
}

SimbodyChain::~SimbodyChain() = default;

double SimbodyChain::track(const double* obs) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < m.n_markers; ++i) m.observations[static_cast<unsigned>(i)] = Vec3(obs[3 * i], obs[3 * i + 1], obs[3 * i + 2]);
  m.markers->moveAllObservations(m.observations);
  return m.assembler->track();
}

double SimbodyChain::assemble_from_rest(const double* obs) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < m.n_markers; ++i) m.observations[static_cast<unsigned>(i)] = Vec3(obs[3 * i], obs[3 * i + 1], obs[3 * i + 2]);
  m.markers->moveAllObservations(m.observations);
  m.assembler->setInternalState(m.rest);
  return m.assembler->assemble();
}

void SimbodyChain::squared_errors(double* out) const {
  for (std::size_t i = 0; i < impl_->n_markers; ++i)
    out[i] = impl_->markers->findCurrentMarkerErrorSquared(Markers::MarkerIx(static_cast<int>(i)));
}

std::vector<double> SimbodyChain::angles() const {
  const Vector& q = impl_->assembler->getInternalState().getQ();
  std::vector<double> out(static_cast<std::size_t>(q.size()));
  for (int i = 0; i < q.size(); ++i) out[static_cast<std::size_t>(i)] = q[i];
  return out;
}

std::size_t SimbodyChain::marker_count() const { return impl_->n_markers; }

}  // namespace rameno_compare

#pragma once
// The bundled default humanoid and marker sets (data/), read as `rameno` reads them; for tests
// that calibrate or solve against the shipped files.
#include <stdexcept>
#include <string>
#include <utility>

#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_set.hpp"

namespace rameno::testing {

inline model::Skeleton bundled_humanoid() {
  auto r = io::read_hanim(std::string(RAMENO_DATA_DIR) + "/models/rameno-humanoid.x3d");
  if (!r.ok()) throw std::runtime_error(r.error().to_string());
  return std::move(r).value();
}

inline mocap::MarkerSet bundled_marker_set(const std::string& name) {
  auto r = io::load_marker_set(std::string(RAMENO_DATA_DIR) + "/markersets/" + name + ".json");
  if (!r.ok()) throw std::runtime_error(r.error().to_string());
  return std::move(r).value();
}

}  // namespace rameno::testing

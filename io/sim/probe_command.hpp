#pragma once
// `cellsim probe`: the static equilibrium of one commanded pose, printed as key=value lines.
// The peg descends straight onto the pose from free space above it (friction is path
// dependent, so the path is part of the question); with --via, it first descends onto the
// first via pose, then moves straight from pose to pose, ending at --pose. The wrench is the
// contact alone (no gravity, noise, drift or quantisation), tool frame, about the tip.
#include <ostream>
#include <string>
#include <vector>

#include "io/sim/contact_model.hpp"

namespace rac::sim {

/// Parses "x,y,z,rx,ry,rz" (mm, deg). @throw ConfigError naming the bad field.
Pose6 parse_pose(const std::string& text);

/// Prints fx fy fz mx my mz (lb, lb·in, tool frame, about the tip), state, depth_mm,
/// ax ay az arx ary arz (mm, deg), contacts and converged (1/0), one key=value per line.
void print_probe(const ContactResult& result, std::ostream& out);

}  // namespace rac::sim

#pragma once
// `cellsim probe`: the static equilibrium of one commanded pose, printed as key=value lines.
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

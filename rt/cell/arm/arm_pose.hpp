#pragma once
// The arm's pose as the cell computes with it: x y z [mm], rx ry rz [deg], as VAL reports it.
// The same six numbers carry an increment (a motion relative to where the arm is:
// MotionPort::move, the NNC's motions) and a pose (VAL's answer, the motion envelope's origin
// and the target it checks).
//
// Its own folder, a leaf of rt/cell's folder graph (it includes nothing of rt/cell): the lowest
// layer, safety (the motion envelope), and the layers that ask it (insertion, controller) name
// one type without a folder cycle. It used to be declared in insertion/cell_ports.hpp, which made
// safety include insertion while insertion includes safety (issue #15).
#include <Eigen/Core>

namespace rac::cell {

using Pose = Eigen::Matrix<double, 6, 1>;  // x y z [mm], rx ry rz [deg]

}  // namespace rac::cell

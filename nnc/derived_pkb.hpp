#pragma once
// Primitive knowledge bases derived from the rules in BRIEF ("The NNC"), until the simulated
// cell teaches them (a later `cellsim teach` command re-teaches config/kb/ through the save
// API). The derivation, in the project's sign convention (wrench.hpp: the wrench the
// environment exerts on the peg, tool frame, Z up, about the peg tip centre):
//  - the motion that relieves a dominant component moves the peg the way the environment
//    pushes it, i.e. away from the obstacle: fx > 0 (a wall on the -X side pushing toward +X)
//    -> X+; likewise fy -> Y±, mx -> Rx±, my -> Ry±, mz -> Rz± (a restoring moment points
//    back toward alignment);
//  - free space (no force, all inputs 0.5) -> Z- (keep descending); pressing down onto a
//    surface (fz > 0) -> Z+;
//  - rim (chamferless): the peg rests on the hole's edge with its overhang over the hole; the
//    support acts at r on the far side, M = r × F, so a hole toward -X gives (fz > 0, my < 0)
//    -> X-, toward +X (my > 0) -> X+, toward -Y (mx > 0) -> Y-, toward +Y (mx < 0) -> Y+;
//  - chamfer edge: the chamfer pushes the peg up and toward the hole, (fx < 0, fz > 0, my < 0)
//    -> X- and the mirrored three; chamfer corners of a twisted square peg: the chamfer
//    pushes each protruding corner back, a restoring mz: mz < 0 -> Rz-, mz > 0 -> Rz+, taught
//    at a light and a firm contact.
// Magnitudes: a dominant component of 7.5 lb / lb·in (half of the 15 lb full scale, the ~5-10
// lb one 0.4 mm step into a surface gives); rim contact 6 lb with the support 0.5 in from the
// centre (3 lb·in); chamfer contact 4 lb at the 0.49 in peg radius (2 lb·in).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "nnc/knowledge_base.hpp"

namespace rac::nnc {

enum class PkbKind : std::uint8_t {
  kChamfered = 0,     ///< the 12 primitive pairs
  kChamferless = 1,   ///< PKB + 4 rim pairs (16)
  kChamferPrime = 2,  ///< PKB' = PKB + 8 chamfer pairs (20), for angular misalignment
};

/// "chamfered", "chamferless", "chamfer-prime".
std::string_view to_string(PkbKind kind) noexcept;
std::optional<PkbKind> parse_pkb_kind(std::string_view text) noexcept;

/// The derived PKB of `kind`, scaled with `scaling`, carrying `params`.
/// @throw ParameterError on invalid scaling or parameters.
KnowledgeBase derived_pkb(PkbKind kind, const FtScaling& scaling = {},
                          const FamParams& params = {});

/// The header comment written above a derived PKB's records: what it is, how it was derived,
/// the sign convention, and one line per pair with its wrench [lb, lb·in].
std::string derived_pkb_header(PkbKind kind, const FtScaling& scaling = {});

}  // namespace rac::nnc

#pragma once
// JR3 coordinate transforms: a chain of up to 8 links {type, amount} (memory_map.hpp LinkType),
// turned into one 6×6 wrench matrix that the DSP (or the host) applies to every sample.
//
// Semantics (the card's exact conventions are not public; these are the project's, and the
// tests pin them):
//  - links apply in order: link 0 first, each to the wrench the previous links produced, so a
//    later link's distances and axes are those of the frame the earlier links made;
//  - translate X/Y/Z by d [in]: the same forces, moments taken about the point d of the current
//    frame: m' = m - d × f;
//  - rotate X/Y/Z by θ [deg]: the frame turns by θ about that axis (right hand); the wrench is
//    expressed in the turned frame: f' = Rᵀ f, m' = Rᵀ m;
//  - negate: the axes whose bit (0 fx .. 5 mz) is set in the amount change sign.
// Link amounts on the card are 16-bit words: translations in mils, rotations in 1/100 degree.
#include <array>
#include <cstdint>
#include <vector>

#include "io/jr3/memory_map.hpp"

namespace rac::jr3 {

/// One link in engineering units: translations [in], rotations [deg], negate = axis bit mask.
struct Link {
  LinkType type = LinkType::kEnd;
  double amount = 0;
};

/// The matrix of one link.
WrenchMatrix link_matrix(const Link& link) noexcept;
/// The matrix of a chain (stops at the first kEnd). Identity for an empty chain.
WrenchMatrix chain_matrix(const Link* links, int count) noexcept;
inline WrenchMatrix chain_matrix(const std::vector<Link>& links) noexcept {
  return chain_matrix(links.data(), static_cast<int>(links.size()));
}

/// A link to and from its two 16-bit memory-map words (type, amount).
std::array<std::uint16_t, 2> encode_link(const Link& link) noexcept;
Link decode_link(std::uint16_t type, std::uint16_t amount) noexcept;

/// Moves a wrench to another point and frame the other way round: the 6×6 matrix that maps a
/// wrench at the sensor origin to one at point `p` [in] in a frame rotated by `r` (columns are
/// the new axes in sensor coordinates). Used for the host-side sensor→tool transform.
WrenchMatrix wrench_transform(const Eigen::Matrix3d& r, const Eigen::Vector3d& p) noexcept;

}  // namespace rac::jr3

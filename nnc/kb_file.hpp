#pragma once
// Knowledge-base files: a CSV text a person can read and edit.
//
//   # free comment lines (anywhere; not checksummed, so headers can be edited freely)
//   format,rac-kb,1
//   scaling,fx=15,fy=15,fz=15,mx=15,my=15,mz=15          full scale per axis [lb, lb·in]
//   params,alpha=0.001,beta=1,rho_a=0.2,rho_ab=0.7,rho_b=0.9,epsilon=0.001,epochs=2
//   columns,fx,fy,fz,mx,my,mz,motion,origin,insertion,step
//   pair,0.5,0.5,0.5,0.5,0.5,0.5,Z-,pkb,0,0               scaled pattern in [0, 1] (0.5 = 0)
//   ...                                                    PKB pairs first, then learnt ones
//   checksum,fnv1a64,<16 hex digits>
// The checksum is FNV-1a (64 bit) over every record line above it (comments and blank lines
// excluded), each line trimmed of surrounding blanks and '\r' and followed by '\n'. A hand
// edit of a record must update it: `rac-nnc kb check` prints the value the contents give.
//
// Saving is atomic: the text goes to a temporary file in the same directory, is fsync'ed,
// renamed over the target, and the directory is fsync'ed; a crash leaves either the old file
// or the new one, never half of one. Loading parses into a fresh KnowledgeBase and returns it,
// so a failed load leaves whatever the caller already holds untouched (strong guarantee).
//
// None of this is real-time: it allocates and does file I/O. Call it from a non-RT thread.
#include <filesystem>
#include <string>
#include <string_view>

#include "nnc/knowledge_base.hpp"

namespace rac::nnc {

inline constexpr int kKbFormatVersion = 1;
/// Largest file load_knowledge_base reads [bytes]: ~100 bytes a pair, so 100 times the
/// default capacity; anything larger (e.g. /dev/zero) is refused, not read until memory ends.
inline constexpr std::size_t kMaxKbFileBytes = std::size_t{8} << 20;
/// Full scale bounds per axis [lb, lb·in]: the JR3 100M40 is rated about 25 lb and 50 lb·in;
/// a scale far outside what it measures (1e300, 1e-300) is a damaged or foreign file.
inline constexpr double kMinFullScale = 0.5;
inline constexpr double kMaxFullScale = 1000.0;

/// The file text for `kb`; `header` lines (split on '\n') are written as "# " comments first.
std::string format_knowledge_base(const KnowledgeBase& kb, std::string_view header = {});

/// Parses a knowledge-base text. `file_name` only names the source in errors.
/// @param capacity the returned KB's capacity; 0 = max(KnowledgeBase::kDefaultCapacity, pairs)
/// @throw KnowledgeBaseError "FILE:LINE: reason" for any malformed, missing or extra record,
///        a value out of range, more pairs than `capacity`, or a checksum mismatch.
KnowledgeBase parse_knowledge_base(std::string_view text, const std::string& file_name,
                                   std::size_t capacity = 0);

/// Reads and parses a regular file of at most kMaxKbFileBytes (a directory, FIFO or device is
/// refused without reading it). @throw KnowledgeBaseError (line 0 when it cannot be read).
KnowledgeBase load_knowledge_base(const std::filesystem::path& path, std::size_t capacity = 0);

/// Removes the temporaries save_knowledge_base left beside `path` when its process was killed
/// mid-save (".<name>.tmp.<pid>.<n>" of a pid that no longer runs). Call at start.
/// @return how many were removed
std::size_t remove_stale_temporaries(const std::filesystem::path& path);

/// Writes atomically (see the file comment). @throw KnowledgeBaseError naming the path and
/// the system error; the target is then unchanged and no temporary file is left behind.
void save_knowledge_base(const KnowledgeBase& kb, const std::filesystem::path& path,
                         std::string_view header = {});

/// FNV-1a 64 of the record lines, as used by the checksum line (16 lower-case hex digits).
std::string kb_checksum(std::string_view records);

}  // namespace rac::nnc

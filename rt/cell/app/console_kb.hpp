#pragma once
// `kb show`: the knowledge base the cell runs on, as the operator needs to know it: where it
// came from, how big it is, what the network made of it per motion, and the checksum its file
// would carry (nnc/kb_file.hpp), so two cells or a saved file can be compared at a glance.
//
//   OK- file /etc/rac/kb/pkb_chamfered.csv (loaded; learnt pairs since are not in it)
//   OK- pairs 14 of 1024 (pkb 12, learnt 2)
//   OK- categories 13 (ART_a committed nodes)
//   OK- checksum fnv1a64 0123456789abcdef (of the pairs as they are now)
//   OK- motion X+ pairs 1 (pkb 1, learnt 0) categories 1
//   ...one line per motion
//   OK kb pairs=14 pkb=12 learnt=2 categories=13 checksum=0123456789abcdef
//
// The NNC belongs to the control thread, so the console never reads it while a job may run:
// the view is taken on the job's thread when a job that can change the knowledge base ends
// (and once at start-up), and `kb show` returns the last one, saying when it was taken.
#include <filesystem>
#include <string>
#include <vector>

#include "nnc/controller.hpp"

namespace rac::cell {

struct KbView {
  std::vector<std::string> lines;  ///< the continuation lines above
  std::string last;                ///< the final line's key=value summary
};

/// The view of `nnc`'s knowledge base, loaded from `file`. Allocates; the thread that owns
/// `nnc` (or while nothing runs on it).
[[nodiscard]] KbView describe_knowledge_base(const nnc::NncController& nnc,
                                             const std::filesystem::path& file);

}  // namespace rac::cell

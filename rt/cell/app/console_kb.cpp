#include "rt/cell/app/console_kb.hpp"

#include <array>

#include "nnc/kb_file.hpp"

namespace rac::cell {
namespace {

struct MotionCounts {
  std::size_t pkb = 0;
  std::size_t learnt = 0;
  Eigen::Index categories = 0;
};

// The value of the file text's "checksum,fnv1a64,<hex>" line: the checksum a saved file gets.
std::string checksum_of(const nnc::KnowledgeBase& kb) {
  const std::string text = nnc::format_knowledge_base(kb);
  static constexpr std::string_view kKey = "checksum,fnv1a64,";
  const auto at = text.find(kKey);
  if (at == std::string::npos) return "none";
  const auto from = at + kKey.size();
  return text.substr(from, text.find('\n', from) - from);
}

}  // namespace

KbView describe_knowledge_base(const nnc::NncController& nnc, const std::filesystem::path& file) {
  const nnc::KnowledgeBase& kb = nnc.knowledge_base();
  std::array<MotionCounts, nnc::kMotionCount> per{};
  const auto index_of = [](nnc::Motion m) {
    for (std::size_t i = 0; i < nnc::kAllMotions.size(); ++i) {
      if (nnc::kAllMotions[i] == m) return i;
    }
    return nnc::kAllMotions.size();
  };
  for (const auto& pair : kb.pairs()) {
    const auto i = index_of(pair.motion);
    if (i == per.size()) continue;
    (pair.origin == nnc::Origin::kPkb ? per[i].pkb : per[i].learnt) += 1;
  }
  const auto& network = nnc.network();
  for (Eigen::Index j = 0; j < network.categories(); ++j) {
    const auto motion = network.motion_of(network.artmap().label_of(j));
    if (!motion) continue;
    const auto i = index_of(*motion);
    if (i < per.size()) ++per[i].categories;
  }
  const std::string checksum = checksum_of(kb);
  KbView view;
  view.lines.push_back("file " + (file.empty() ? std::string("(none: built in memory)")
                                               : file.string() + " (as loaded; pairs learnt "
                                                                 "since are not in it)"));
  view.lines.push_back("pairs " + std::to_string(kb.size()) + " of " +
                       std::to_string(kb.capacity()) + " (pkb " + std::to_string(kb.pkb_size()) +
                       ", learnt " + std::to_string(kb.learnt_size()) + ")");
  view.lines.push_back("categories " + std::to_string(network.categories()) +
                       " (ART_a committed nodes)");
  view.lines.push_back("checksum fnv1a64 " + checksum + " (of the pairs as they are now)");
  for (std::size_t i = 0; i < per.size(); ++i) {
    view.lines.push_back("motion " + std::string(nnc::to_string(nnc::kAllMotions[i])) + " pairs " +
                         std::to_string(per[i].pkb + per[i].learnt) + " (pkb " +
                         std::to_string(per[i].pkb) + ", learnt " + std::to_string(per[i].learnt) +
                         ") categories " + std::to_string(per[i].categories));
  }
  view.last = "kb pairs=" + std::to_string(kb.size()) + " pkb=" + std::to_string(kb.pkb_size()) +
              " learnt=" + std::to_string(kb.learnt_size()) +
              " categories=" + std::to_string(network.categories()) + " checksum=" + checksum;
  return view;
}

}  // namespace rac::cell

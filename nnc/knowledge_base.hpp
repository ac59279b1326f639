#pragma once
// The cell's knowledge: an ordered list of (scaled F/T pattern, motion, origin) pairs.
//
// The primitive pairs (PKB, origin kPkb) always come first, then the pairs learnt on-line
// (origin kLearnt, with the insertion and step they came from); PKB + learnt = the Enhanced
// KB (EKB). Order matters: retraining presents the pairs in this order.
// The knowledge base also carries the F/T scaling and the network parameters it was built
// with, so a saved file says how to read its patterns (see kb_file.hpp).
//
// Capacity (maximum number of pairs) is reserved at construction: try_add_learnt() and
// drop_learnt() never allocate, so the NNC worker may call them per step.
// Thread rules: not thread-safe; the NNC worker owns it.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "nnc/ft_scaling.hpp"
#include "nnc/fuzzy_artmap.hpp"
#include "nnc/motion.hpp"

namespace rac::nnc {

enum class Origin : std::uint8_t { kPkb = 0, kLearnt = 1 };

/// "pkb", "learnt" (the spelling in files).
std::string_view to_string(Origin o) noexcept;
std::optional<Origin> parse_origin(std::string_view text) noexcept;

struct KbPair {
  Pattern pattern = Pattern::Constant(0.5);  ///< scaled F/T before the motion, each in [0, 1]
  Motion motion = kInsertionMotion;          ///< the motion that relieved it
  Origin origin = Origin::kPkb;
  std::uint32_t insertion = 0;  ///< insertion number it was learnt in (0 for taught pairs)
  std::uint32_t step = 0;       ///< step within that insertion (0 for taught pairs)
};

class KnowledgeBase {
 public:
  static constexpr std::size_t kDefaultCapacity = 1024;

  /// @param capacity maximum number of pairs (> 0). @throw ParameterError if 0.
  explicit KnowledgeBase(std::size_t capacity = kDefaultCapacity);

  /// Appends a primitive pair (teaching or loading). Not real-time.
  /// @throw InputError if a pattern value is not finite or outside [0, 1], or the KB is full;
  ///        @throw ParameterError if learnt pairs already exist (the PKB must come first).
  void add_primitive(const Pattern& pattern, Motion motion);
  /// Appends any pair (loading a file); the same checks as add_primitive, plus PKB ordering.
  void add(const KbPair& pair);

  /// Appends a learnt pair. Real-time safe: no allocation.
  /// @return false (nothing added) when the KB is full or a pattern value is not in [0, 1].
  [[nodiscard]] bool try_add_learnt(const Pattern& pattern, Motion motion, std::uint32_t insertion,
                                    std::uint32_t step) noexcept;

  /// Learning state START: forget every learnt pair (back to the PKB). No allocation.
  void drop_learnt() noexcept { pairs_.resize(pkb_size_); }

  [[nodiscard]] std::span<const KbPair> pairs() const noexcept { return pairs_; }
  [[nodiscard]] std::span<const KbPair> pkb() const noexcept {
    return std::span<const KbPair>(pairs_).first(pkb_size_);
  }
  [[nodiscard]] std::size_t size() const noexcept { return pairs_.size(); }
  [[nodiscard]] std::size_t pkb_size() const noexcept { return pkb_size_; }
  [[nodiscard]] std::size_t learnt_size() const noexcept { return pairs_.size() - pkb_size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

  [[nodiscard]] const FtScaling& scaling() const noexcept { return scaling_; }
  [[nodiscard]] const FamParams& params() const noexcept { return params_; }
  /// @throw ParameterError on invalid values (the KB keeps the old ones).
  void set_scaling(const FtScaling& scaling);
  void set_params(const FamParams& params);

  /// Same pairs, scaling and parameters (capacity is not compared).
  friend bool operator==(const KnowledgeBase& a, const KnowledgeBase& b) noexcept;

 private:
  std::size_t capacity_;
  std::size_t pkb_size_ = 0;
  std::vector<KbPair> pairs_;
  FtScaling scaling_;
  FamParams params_;
};

bool operator==(const KbPair& a, const KbPair& b) noexcept;

}  // namespace rac::nnc

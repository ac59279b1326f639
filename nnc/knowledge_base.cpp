#include "nnc/knowledge_base.hpp"

#include <array>
#include <string>

#include "nnc/errors.hpp"
#include "nnc/input_check.hpp"

namespace rac::nnc {
namespace {
constexpr std::array<std::string_view, 2> kOriginNames = {"pkb", "learnt"};
}  // namespace

std::string_view to_string(Origin o) noexcept { return kOriginNames[static_cast<std::size_t>(o)]; }

std::optional<Origin> parse_origin(std::string_view text) noexcept {
  if (text == kOriginNames[0]) return Origin::kPkb;
  if (text == kOriginNames[1]) return Origin::kLearnt;
  return std::nullopt;
}

KnowledgeBase::KnowledgeBase(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw ParameterError("knowledge base capacity must be at least 1 pair");
  pairs_.reserve(capacity);
}

void KnowledgeBase::add_primitive(const Pattern& pattern, Motion motion) {
  KbPair pair;
  pair.pattern = pattern;
  pair.motion = motion;
  add(pair);
}

void KnowledgeBase::add(const KbPair& pair) {
  throw_if_bad(check_unit_interval(pair.pattern, 6), "knowledge base pattern");
  if (pairs_.size() >= capacity_) {
    throw InputError("knowledge base is full (capacity " + std::to_string(capacity_) + " pairs)");
  }
  if (pair.origin == Origin::kPkb && learnt_size() > 0) {
    throw ParameterError("a PKB pair cannot follow learnt pairs (the PKB comes first)");
  }
  pairs_.push_back(pair);
  if (pair.origin == Origin::kPkb) ++pkb_size_;
}

bool KnowledgeBase::try_add_learnt(const Pattern& pattern, Motion motion, std::uint32_t insertion,
                                   std::uint32_t step) noexcept {
  if (pairs_.size() >= capacity_ || !check_unit_interval(pattern, 6).ok()) return false;
  pairs_.push_back(KbPair{pattern, motion, Origin::kLearnt, insertion, step});
  return true;
}

void KnowledgeBase::set_scaling(const FtScaling& scaling) {
  validate(scaling);
  scaling_ = scaling;
}

void KnowledgeBase::set_params(const FamParams& params) {
  validate(params);
  params_ = params;
}

bool operator==(const KbPair& a, const KbPair& b) noexcept {
  return a.pattern == b.pattern && a.motion == b.motion && a.origin == b.origin &&
         a.insertion == b.insertion && a.step == b.step;
}

bool operator==(const KnowledgeBase& a, const KnowledgeBase& b) noexcept {
  const auto& fa = a.params_;
  const auto& fb = b.params_;
  const bool same_params = fa.alpha == fb.alpha && fa.beta == fb.beta && fa.rho_a == fb.rho_a &&
                           fa.rho_ab == fb.rho_ab && fa.rho_b == fb.rho_b &&
                           fa.epsilon == fb.epsilon && fa.epochs == fb.epochs;
  return same_params && a.scaling_.full_scale == b.scaling_.full_scale &&
         a.pkb_size_ == b.pkb_size_ && a.pairs_ == b.pairs_;
}

}  // namespace rac::nnc

#include "nnc/derived_pkb.hpp"

#include <vector>

#include "nnc/text_fields.hpp"

namespace rac::nnc {
namespace {

struct TaughtPair {
  Wrench wrench;  // [lb, lb·in]
  Motion motion;
  const char* why;
};

Wrench wrench(double fx, double fy, double fz, double mx, double my, double mz) {
  Wrench w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

constexpr double kDominant = 7.5;  // lb or lb·in: half of the 15 lb full scale

std::vector<TaughtPair> primitive_pairs() {
  const double d = kDominant;
  return {
      {wrench(0, 0, 0, 0, 0, 0), Motion::kZMinus, "free space: keep descending"},
      {wrench(0, 0, d, 0, 0, 0), Motion::kZPlus, "pressing down onto a surface: back up"},
      {wrench(d, 0, 0, 0, 0, 0), Motion::kXPlus, "wall on the -X side pushes toward +X"},
      {wrench(-d, 0, 0, 0, 0, 0), Motion::kXMinus, "wall on the +X side pushes toward -X"},
      {wrench(0, d, 0, 0, 0, 0), Motion::kYPlus, "wall on the -Y side pushes toward +Y"},
      {wrench(0, -d, 0, 0, 0, 0), Motion::kYMinus, "wall on the +Y side pushes toward -Y"},
      {wrench(0, 0, 0, d, 0, 0), Motion::kRxPlus, "moment +mx: rotate with it"},
      {wrench(0, 0, 0, -d, 0, 0), Motion::kRxMinus, "moment -mx: rotate with it"},
      {wrench(0, 0, 0, 0, d, 0), Motion::kRyPlus, "moment +my: rotate with it"},
      {wrench(0, 0, 0, 0, -d, 0), Motion::kRyMinus, "moment -my: rotate with it"},
      {wrench(0, 0, 0, 0, 0, d), Motion::kRzPlus, "square peg twisted -Rz in its hole"},
      {wrench(0, 0, 0, 0, 0, -d), Motion::kRzMinus, "square peg twisted +Rz in its hole"},
  };
}

std::vector<TaughtPair> rim_pairs() {
  return {
      {wrench(0, 0, 6, 0, -3, 0), Motion::kXMinus, "rim: hole toward -X"},
      {wrench(0, 0, 6, 0, 3, 0), Motion::kXPlus, "rim: hole toward +X"},
      {wrench(0, 0, 6, 3, 0, 0), Motion::kYMinus, "rim: hole toward -Y"},
      {wrench(0, 0, 6, -3, 0, 0), Motion::kYPlus, "rim: hole toward +Y"},
  };
}

std::vector<TaughtPair> chamfer_pairs() {
  return {
      {wrench(-4, 0, 4, 0, -2, 0), Motion::kXMinus, "edge on the +X chamfer"},
      {wrench(4, 0, 4, 0, 2, 0), Motion::kXPlus, "edge on the -X chamfer"},
      {wrench(0, -4, 4, 2, 0, 0), Motion::kYMinus, "edge on the +Y chamfer"},
      {wrench(0, 4, 4, -2, 0, 0), Motion::kYPlus, "edge on the -Y chamfer"},
      {wrench(0, 0, 2, 0, 0, -1.5), Motion::kRzMinus, "corners on the chamfer, light, twisted +Rz"},
      {wrench(0, 0, 2, 0, 0, 1.5), Motion::kRzPlus, "corners on the chamfer, light, twisted -Rz"},
      {wrench(0, 0, 6, 0, 0, -4), Motion::kRzMinus, "corners on the chamfer, firm, twisted +Rz"},
      {wrench(0, 0, 6, 0, 0, 4), Motion::kRzPlus, "corners on the chamfer, firm, twisted -Rz"},
  };
}

std::vector<TaughtPair> pairs_of(PkbKind kind) {
  std::vector<TaughtPair> pairs = primitive_pairs();
  const auto extra = kind == PkbKind::kChamferless    ? rim_pairs()
                     : kind == PkbKind::kChamferPrime ? chamfer_pairs()
                                                      : std::vector<TaughtPair>{};
  pairs.insert(pairs.end(), extra.begin(), extra.end());
  return pairs;
}

std::string wrench_text(const Wrench& w) {
  std::string out = "(";
  for (int k = 0; k < 6; ++k) out += (k ? ", " : "") + text::format_double(w[k]);
  return out + ")";
}

}  // namespace

std::string_view to_string(PkbKind kind) noexcept {
  switch (kind) {
    case PkbKind::kChamfered:
      return "chamfered";
    case PkbKind::kChamferless:
      return "chamferless";
    case PkbKind::kChamferPrime:
      return "chamfer-prime";
  }
  return "unknown";
}

std::optional<PkbKind> parse_pkb_kind(std::string_view text) noexcept {
  for (const PkbKind k : {PkbKind::kChamfered, PkbKind::kChamferless, PkbKind::kChamferPrime}) {
    if (to_string(k) == text) return k;
  }
  return std::nullopt;
}

KnowledgeBase derived_pkb(PkbKind kind, const FtScaling& scaling, const FamParams& params) {
  KnowledgeBase kb;
  kb.set_scaling(scaling);
  kb.set_params(params);
  for (const TaughtPair& p : pairs_of(kind)) {
    kb.add_primitive(scaling.scale(p.wrench).values, p.motion);
  }
  return kb;
}

std::string derived_pkb_header(PkbKind kind, const FtScaling& scaling) {
  std::string h =
      "RAC knowledge base: derived PKB '" + std::string(to_string(kind)) +
      "'.\n"
      "DERIVED from the rules in BRIEF (section 'The NNC'), not taught: the simulated cell's\n"
      "'cellsim teach' command will re-teach this file through the same save API.\n"
      "\n"
      "Sign convention: the wrench is what the ENVIRONMENT exerts on the peg, in the tool frame\n"
      "(Z up, insertion along Z-), about the centre of the peg tip; pressing down gives fz > 0.\n"
      "The motion that relieves a dominant component moves the peg the way the environment\n"
      "pushes it, away from the obstacle: fx > 0 means the obstacle is on the -X side -> X+;\n"
      "the same for fy, and for moments (mx > 0 -> Rx+, a restoring moment points back toward\n"
      "alignment). Free space (all inputs 0.5) -> Z-; pressing down (fz > 0) -> Z+.\n";
  if (kind == PkbKind::kChamferless) {
    h += "Rim pairs: the peg rests on the hole's edge, supported at r on the side away from the\n"
         "hole; M = r x F gives my < 0 for a hole toward -X (-> X-), my > 0 -> X+, mx > 0 for a\n"
         "hole toward -Y (-> Y-), mx < 0 -> Y+: move laterally toward the hole.\n";
  }
  if (kind == PkbKind::kChamferPrime) {
    h += "Chamfer pairs: an edge on the chamfer is pushed up and toward the hole (fx < 0, fz > 0,\n"
         "my < 0 -> X-, and mirrored); the corners of a twisted square peg are pushed back by\n"
         "the chamfer, a restoring mz (mz < 0 -> Rz-), taught at a light and a firm contact.\n";
  }
  h += "\nPairs in order, wrench (fx, fy, fz [lb], mx, my, mz [lb.in]) -> motion:\n";
  for (const TaughtPair& p : pairs_of(kind)) {
    h += "  " + wrench_text(p.wrench) + " -> " + std::string(to_string(p.motion)) + "   " + p.why +
         "\n";
  }
  h += "Patterns are scaled 0.5 + w / (2 x full scale); full scale fx..mz = ";
  for (std::size_t k = 0; k < 6; ++k) {
    h += (k ? ", " : "") + text::format_double(scaling.full_scale[k]);
  }
  return h + ".";
}

}  // namespace rac::nnc

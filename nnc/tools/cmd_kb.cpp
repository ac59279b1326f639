// rac-nnc kb check FILE | kb show FILE | kb compare FILE | kb derive KIND FILE
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "nnc/derived_pkb.hpp"
#include "nnc/errors.hpp"
#include "nnc/kb_file.hpp"
#include "nnc/motion_network.hpp"
#include "nnc/tools/commands.hpp"

namespace rac::nnc::tool {
namespace {

struct KbOptions {
  std::string file;
  std::string kind;
  int probes = 1000;
};

/// Deterministic probe patterns (splitmix64, so every platform draws the same ones), each
/// value uniform in [0.25, 0.75]: wrenches within ±half full scale on every axis.
std::vector<Pattern> probe_patterns(int n) {
  std::uint64_t state = 0x5eed;
  auto next = [&state] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  std::vector<Pattern> out(static_cast<std::size_t>(std::max(n, 0)));
  for (Pattern& p : out) {
    for (int k = 0; k < 6; ++k) p[k] = 0.25 + 0.5 * next();
  }
  return out;
}

Eigen::Index capacity_for(const KnowledgeBase& kb) {
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(kb.size()) * kb.params().epochs);
}

std::string answer_text(const MotionAnswer& a) {
  return a.motion ? std::string(to_string(*a.motion)) : std::string("none");
}

int run_check(const KbOptions& o) {
  const KnowledgeBase kb = load_knowledge_base(o.file);
  std::cout << "ok: " << o.file << ": " << kb.size() << " pairs (" << kb.pkb_size() << " pkb, "
            << kb.learnt_size() << " learnt)\n";
  return 0;
}

int run_show(const KbOptions& o) {
  const KnowledgeBase kb = load_knowledge_base(o.file);
  MotionNetwork net(kb.params(), capacity_for(kb));
  const RebuildReport report = net.rebuild(kb.pairs());
  std::printf(
      "# %s: %zu pairs (%zu pkb, %zu learnt), %ld categories after a full retrain (%d epochs)\n",
      o.file.c_str(), kb.size(), kb.pkb_size(), kb.learnt_size(),
      static_cast<long>(report.categories), kb.params().epochs);
  std::printf("%4s %8s %8s %8s %8s %8s %8s  %-6s %-6s %9s %5s %8s %9s\n", "#", "fx[lb]", "fy[lb]",
              "fz[lb]", "mx[lbin]", "my[lbin]", "mz[lbin]", "motion", "origin", "insertion", "step",
              "category", "predicted");
  std::size_t index = 0;
  for (const KbPair& pair : kb.pairs()) {
    const Wrench w = kb.scaling().unscale(pair.pattern);
    const MotionAnswer a = net.predict(pair.pattern);
    std::printf("%4zu %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f  %-6s %-6s %9u %5u %8ld %9s\n", ++index,
                w[0], w[1], w[2], w[3], w[4], w[5], std::string(to_string(pair.motion)).c_str(),
                std::string(to_string(pair.origin)).c_str(), pair.insertion, pair.step,
                static_cast<long>(a.category + 1), answer_text(a).c_str());
  }
  return 0;
}

/// Full retraining (all pairs, `epochs` times, the cell's rule) against incremental training
/// (starting empty, each pair presented once in order, as if accepted one at a time).
int run_compare(const KbOptions& o) {
  const KnowledgeBase kb = load_knowledge_base(o.file);
  MotionNetwork full(kb.params(), capacity_for(kb));
  MotionNetwork incremental(kb.params(), capacity_for(kb));
  const RebuildReport report = full.rebuild(kb.pairs());
  for (const KbPair& pair : kb.pairs()) (void)incremental.train(pair.pattern, pair.motion);
  std::cout
      << "pair,motion,category_full,predicted_full,category_incremental,predicted_incremental\n";
  std::size_t index = 0, right_full = 0, right_incremental = 0, agree = 0;
  for (const KbPair& pair : kb.pairs()) {
    const MotionAnswer f = full.predict(pair.pattern);
    const MotionAnswer i = incremental.predict(pair.pattern);
    right_full += f.motion == pair.motion ? 1 : 0;
    right_incremental += i.motion == pair.motion ? 1 : 0;
    agree += f.motion == i.motion ? 1 : 0;
    std::cout << ++index << ',' << to_string(pair.motion) << ',' << f.category + 1 << ','
              << answer_text(f) << ',' << i.category + 1 << ',' << answer_text(i) << '\n';
  }
  std::cout << "categories_full=" << report.categories << '\n'
            << "categories_incremental=" << incremental.categories() << '\n'
            << "recalled_full=" << right_full << '/' << kb.size() << '\n'
            << "recalled_incremental=" << right_incremental << '/' << kb.size() << '\n'
            << "predictions_agree=" << agree << '/' << kb.size() << '\n';
  std::size_t probe_agree = 0;
  const auto probes = probe_patterns(o.probes);
  for (const Pattern& p : probes)
    probe_agree += full.predict(p).motion == incremental.predict(p).motion;
  std::cout << "probes_agree=" << probe_agree << '/' << probes.size() << '\n';
  return 0;
}

int run_derive(const KbOptions& o) {
  const auto kind = parse_pkb_kind(o.kind);
  if (!kind) {
    throw ParameterError("unknown PKB kind '" + o.kind +
                         "' (chamfered, chamferless or chamfer-prime)");
  }
  save_knowledge_base(derived_pkb(*kind), o.file, derived_pkb_header(*kind));
  std::cout << "wrote " << o.file << '\n';
  return 0;
}

CLI::App* file_command(CLI::App& kb, const char* name, const char* help, KbOptions& o) {
  CLI::App* cmd = kb.add_subcommand(name, help);
  cmd->add_option("FILE", o.file, "knowledge-base file")->required();
  return cmd;
}

}  // namespace

void add_kb(CLI::App& app, Runner& run) {
  auto o = std::make_shared<KbOptions>();
  CLI::App* kb = app.add_subcommand("kb", "knowledge-base files");
  kb->require_subcommand(1);
  file_command(*kb, "check", "validate a knowledge-base file", *o)->callback([&run, o] {
    run = [o] { return run_check(*o); };
  });
  file_command(*kb, "show", "print it as a table with each pattern's category", *o)
      ->callback([&run, o] { run = [o] { return run_show(*o); }; });
  CLI::App* compare =
      file_command(*kb, "compare", "full retraining against incremental training", *o);
  compare->add_option("--probes", o->probes, "random probe patterns to compare predictions on")
      ->capture_default_str();
  compare->callback([&run, o] { run = [o] { return run_compare(*o); }; });
  CLI::App* derive = kb->add_subcommand("derive", "write a PKB derived from the BRIEF rules");
  derive->add_option("KIND", o->kind, "chamfered, chamferless or chamfer-prime")->required();
  derive->add_option("FILE", o->file, "file to write (atomically)")->required();
  derive->callback([&run, o] { run = [o] { return run_derive(*o); }; });
}

}  // namespace rac::nnc::tool

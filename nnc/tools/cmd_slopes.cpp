// rac-nnc slopes --flat DEG [--moment-per-step M] [--zero-band B] TRACE.csv
#include <iostream>
#include <memory>

#include "nnc/slope_encoder.hpp"
#include "nnc/tools/commands.hpp"

namespace rac::nnc::tool {
namespace {

struct SlopesOptions {
  SlopeEncoderConfig config;
  std::string file;
};

int run_slopes(const SlopesOptions& o) {
  validate(o.config);
  const auto trace = parse_trace(read_csv_file(o.file));
  std::cout << "# Xp,Xn,X,Yp,Yn,Y,Zp,Zn,Z above zero, then the same nine below zero\n";
  for (const SlopeBits& bits : encode_slopes(trace, o.config)) {
    for (std::size_t i = 0; i < bits.size(); ++i) std::cout << (i ? "," : "") << int{bits[i]};
    std::cout << '\n';
  }
  return 0;
}

}  // namespace

void add_slopes(CLI::App& app, Runner& run) {
  auto o = std::make_shared<SlopesOptions>();
  CLI::App* cmd = app.add_subcommand("slopes", "encode a moment trace as 18-bit ART-1 patterns");
  cmd->add_option("--flat", o->config.flat_deg, "|angle| below this is flat [deg], [0, 90)")
      ->required();
  cmd->add_option("--moment-per-step", o->config.moment_per_step,
                  "lb.in drawn as long as one step (> 0)")
      ->capture_default_str();
  cmd->add_option("--zero-band", o->config.zero_band,
                  "readings within +-band [lb.in] count as above and below zero")
      ->capture_default_str();
  cmd->add_option("TRACE", o->file, "CSV step,mx,my,mz")->required();
  cmd->callback([&run, o] { run = [o] { return run_slopes(*o); }; });
}

}  // namespace rac::nnc::tool

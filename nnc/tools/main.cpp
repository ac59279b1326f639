// rac-nnc: the NNC's command-line tool (ART-1 and Fuzzy ARTMAP on CSV files, knowledge-base
// checks, the slope encoder). Malformed input: exit status 2 and one line
// "rac-nnc: FILE:LINE: what is wrong" on stderr.
#include <iostream>

#include "cli/cli.hpp"
#include "nnc/errors.hpp"
#include "nnc/tools/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rac-nnc: Fuzzy ARTMAP, ART-1 and knowledge-base tool of the RAC cell"};
  rac::cli::prepare(app, "rac-nnc");
  app.footer("Exit codes: 0 ok, 1 internal failure, 2 usage or malformed input.");
  app.require_subcommand(1);
  rac::nnc::tool::Runner run;
  rac::nnc::tool::add_art1(app, run);
  rac::nnc::tool::add_fam(app, run);
  rac::nnc::tool::add_kb(app, run);
  rac::nnc::tool::add_slopes(app, run);
  RAC_CLI_PARSE(app, argc, argv);
  try {
    return run ? run() : 2;
  } catch (const rac::nnc::NncError& e) {
    std::cerr << "rac-nnc: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rac-nnc: internal error: " << e.what() << "\n";
    return rac::cli::kFailure;
  }
}

// rac-nnc: the NNC's command-line tool (ART-1 and Fuzzy ARTMAP on CSV files, knowledge-base
// checks, the slope encoder). Malformed input: exit status 2 and one line
// "rac-nnc: FILE:LINE: what is wrong" on stderr.
#include <iostream>

#include "nnc/errors.hpp"
#include "nnc/tools/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rac-nnc: Fuzzy ARTMAP, ART-1 and knowledge-base tool of the RAC cell"};
  app.require_subcommand(1);
  rac::nnc::tool::Runner run;
  rac::nnc::tool::add_art1(app, run);
  rac::nnc::tool::add_fam(app, run);
  rac::nnc::tool::add_kb(app, run);
  rac::nnc::tool::add_slopes(app, run);
  try {
    app.parse(argc, argv);
    return run ? run() : 2;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rac-nnc: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const rac::nnc::NncError& e) {
    std::cerr << "rac-nnc: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rac-nnc: internal error: " << e.what() << "\n";
    return 3;
  }
}

// rac-nnc art1 --rho R [--L 2] [--epochs 2] FILE.csv
#include <iostream>
#include <memory>

#include "nnc/art1.hpp"
#include "nnc/csv_reader.hpp"
#include "nnc/errors.hpp"
#include "nnc/fuzzy_artmap.hpp"
#include "nnc/tools/commands.hpp"

namespace rac::nnc::tool {
namespace {

struct Art1Options {
  double rho = 0.0;
  double l = 2.0;
  int epochs = 2;
  std::string file;
};

int run_art1(const Art1Options& o) {
  validate_art1_vigilance(o.rho);
  if (o.epochs < 1 || o.epochs > kMaxEpochs) {
    throw ParameterError("--epochs must be from 1 to " + std::to_string(kMaxEpochs) + ", got " +
                         std::to_string(o.epochs));
  }
  const CsvTable table = read_csv_file(o.file);
  const Eigen::MatrixXd rows = parse_binary_rows(table);
  // Each presentation commits at most one node: rows · epochs nodes always suffice.
  Art1 net(rows.rows(), rows.cols() * o.epochs, o.l);
  std::cout << "epoch,row,category,new\n";
  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    for (Eigen::Index r = 0; r < rows.cols(); ++r) {
      const Art1Result result = net.train_one(rows.col(r), o.rho);
      if (result.status == Art1Status::kInvalidInput ||
          result.status == Art1Status::kCapacityFull) {
        throw CsvError(table.file, table.rows[static_cast<std::size_t>(r)].line,
                       result.status == Art1Status::kInvalidInput ? describe(result.check)
                                                                  : "ART-1 capacity exhausted");
      }
      std::cout << epoch << ',' << r + 1 << ',' << result.category + 1 << ','
                << (result.status == Art1Status::kNewCategory ? 1 : 0) << '\n';
    }
  }
  std::cout << "categories=" << net.committed() << '\n';
  return 0;
}

}  // namespace

void add_art1(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<Art1Options>();
  CLI::App* cmd = app.add_subcommand("art1", "cluster binary CSV rows with ART-1 (fast learning)");
  cmd->add_option("--rho", opts->rho, "vigilance in [0, 1]")->required();
  cmd->add_option("--L", opts->l, "choice parameter L > 1")->capture_default_str();
  cmd->add_option("--epochs", opts->epochs, "presentations of the whole file")
      ->capture_default_str();
  cmd->add_option("FILE", opts->file, "CSV of 0/1 values, '#' comments")->required();
  cmd->callback([&run, opts] { run = [opts] { return run_art1(*opts); }; });
}

}  // namespace rac::nnc::tool

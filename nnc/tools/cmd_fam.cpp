// rac-nnc fam --train TRAIN.csv --test TEST.csv [--rho-a ...] ...
#include <iostream>
#include <map>
#include <memory>

#include "nnc/csv_reader.hpp"
#include "nnc/errors.hpp"
#include "nnc/fuzzy_artmap.hpp"
#include "nnc/text_fields.hpp"
#include "nnc/tools/commands.hpp"

namespace rac::nnc::tool {
namespace {

struct FamOptions {
  FamParams params;
  std::string train;
  std::string test;
};

/// The distinct training labels, in order of first appearance, and each row's label index.
struct LabelSet {
  std::vector<std::string> names;
  std::vector<Eigen::Index> of_row;
};

LabelSet index_labels(const std::vector<std::string>& labels) {
  LabelSet set;
  std::map<std::string, Eigen::Index> seen;
  for (const std::string& label : labels) {
    const auto [it, inserted] = seen.emplace(label, static_cast<Eigen::Index>(set.names.size()));
    if (inserted) set.names.push_back(label);
    set.of_row.push_back(it->second);
  }
  return set;
}

int run_fam(const FamOptions& o) {
  validate(o.params);
  const LabelledRows train = parse_labelled_rows(read_csv_file(o.train));
  const LabelledRows test = parse_labelled_rows(read_csv_file(o.test), train.inputs.rows());
  const LabelSet labels = index_labels(train.labels);
  const auto n_labels = static_cast<Eigen::Index>(labels.names.size());
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n_labels, train.inputs.cols());  // one-hot labels
  for (Eigen::Index r = 0; r < b.cols(); ++r)
    b(labels.of_row[static_cast<std::size_t>(r)], r) = 1.0;

  const Eigen::Index rows = train.inputs.cols();
  FuzzyArtmap net(train.inputs.rows(), n_labels, rows * o.params.epochs, n_labels, o.params);
  // ART_b node -> the label that created it (two one-hot codes of L labels match at 1 - 2/L,
  // so every label has its own node when ρ_b > 1 - 2/L).
  std::vector<std::string> label_of_b(static_cast<std::size_t>(n_labels));
  for (int epoch = 0; epoch < o.params.epochs; ++epoch) {
    for (Eigen::Index r = 0; r < rows; ++r) {
      const TrainResult t = net.train_one(train.inputs.col(r), b.col(r));
      if (t.category_b >= 0 && label_of_b[static_cast<std::size_t>(t.category_b)].empty()) {
        label_of_b[static_cast<std::size_t>(t.category_b)] =
            train.labels[static_cast<std::size_t>(r)];
      }
    }
  }
  std::cout << "categories_a=" << net.art_a().committed() << '\n'
            << "categories_b=" << net.art_b().committed() << '\n'
            << "row,predicted,category_a\n";
  std::size_t correct = 0;
  for (Eigen::Index r = 0; r < test.inputs.cols(); ++r) {
    const Prediction p = net.predict(test.inputs.col(r));
    const std::string predicted =
        p.ok() ? label_of_b[static_cast<std::size_t>(p.category_b)] : "none";
    if (p.ok() && predicted == test.labels[static_cast<std::size_t>(r)]) ++correct;
    std::cout << r + 1 << ',' << predicted << ',' << (p.ok() ? p.category_a + 1 : 0) << '\n';
  }
  std::cout << "accuracy="
            << text::format_double(static_cast<double>(correct) /
                                   static_cast<double>(test.inputs.cols()))
            << '\n';
  return 0;
}

}  // namespace

void add_fam(CLI::App& app, Runner& run) {
  auto o = std::make_shared<FamOptions>();
  CLI::App* cmd = app.add_subcommand("fam", "train Fuzzy ARTMAP on one CSV, predict another");
  cmd->add_option("--train", o->train, "rows: values in [0, 1], then a label")->required();
  cmd->add_option("--test", o->test, "rows like --train; labels score the accuracy")->required();
  cmd->add_option("--rho-a", o->params.rho_a, "baseline vigilance of ART_a, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--rho-ab", o->params.rho_ab, "map-field vigilance, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--rho-b", o->params.rho_b, "vigilance of ART_b, [0, 1]")->capture_default_str();
  cmd->add_option("--alpha", o->params.alpha, "choice parameter, > 0")->capture_default_str();
  cmd->add_option("--beta", o->params.beta, "learning rate, (0, 1]")->capture_default_str();
  cmd->add_option("--epochs", o->params.epochs, "presentations of TRAIN, >= 1")
      ->capture_default_str();
  cmd->add_option("--epsilon", o->params.epsilon, "match-tracking increment, [0, 1]")
      ->capture_default_str();
  cmd->callback([&run, o] { run = [o] { return run_fam(*o); }; });
}

}  // namespace rac::nnc::tool

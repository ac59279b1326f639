// libFuzzer target: the tool's CSV reader and the three row parsers (ART-1 bits, labelled
// Fuzzy ARTMAP rows, slope traces), each followed by the network or encoder it feeds.
// Every input must parse or throw CsvError; nothing may crash.
#include <cstdint>
#include <string_view>

#include "nnc/art1.hpp"
#include "nnc/csv_reader.hpp"
#include "nnc/errors.hpp"
#include "nnc/fuzzy_artmap.hpp"
#include "nnc/slope_encoder.hpp"

namespace {

void art1(const rac::nnc::CsvTable& table) {
  const Eigen::MatrixXd rows = rac::nnc::parse_binary_rows(table);
  rac::nnc::Art1 net(rows.rows(), rows.cols(), 2.0);
  for (Eigen::Index r = 0; r < rows.cols(); ++r) (void)net.train_one(rows.col(r), 0.6);
}

void fam(const rac::nnc::CsvTable& table) {
  const rac::nnc::LabelledRows rows = rac::nnc::parse_labelled_rows(table);
  rac::nnc::FuzzyArtmap net(rows.inputs.rows(), 2, rows.inputs.cols(), 2, rac::nnc::FamParams{});
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2);
  for (Eigen::Index r = 0; r < rows.inputs.cols(); ++r) {
    b.setZero();
    b[rows.labels[static_cast<std::size_t>(r)].size() % 2] = 1.0;
    (void)net.train_one(rows.inputs.col(r), b);
    (void)net.predict(rows.inputs.col(r));
  }
}

void slopes(const rac::nnc::CsvTable& table) {
  (void)rac::nnc::encode_slopes(rac::nnc::parse_trace(table), rac::nnc::SlopeEncoderConfig{});
}

template <typename F>
void guarded(F f, const rac::nnc::CsvTable& table) {
  try {
    f(table);
  } catch (const rac::nnc::CsvError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 8192) return 0;  // keep each run short: the networks are O(rows²) at worst
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const rac::nnc::CsvTable table = rac::nnc::read_csv(text, "fuzz.csv");
    guarded(art1, table);
    guarded(fam, table);
    guarded(slopes, table);
  } catch (const rac::nnc::CsvError&) {
  }
  return 0;
}

// Links the installed rac_nnc (Fuzzy ARTMAP) and rac_io_val (the ALTER frame codec): learns one
// pair and recalls it, frames three bytes and decodes them back. Prints "ok" and exits 0 when
// both round trips hold.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstdio>

#include "io/val/frame_codec.hpp"
#include "nnc/fuzzy_artmap.hpp"

int main() {
  rac::nnc::FuzzyArtmap fam(2, 1, 4, 4, rac::nnc::FamParams{});
  Eigen::VectorXd a(2), b(1);
  a << 0.2, 0.7;
  b << 1.0;
  const auto trained = fam.train_one(a, b);
  const auto recalled = fam.predict(a);
  const bool nnc_ok = recalled.ok() && recalled.category_b == trained.category_b;

  const std::array<std::uint8_t, 3> data{0x01, 0x90, 0x7f};
  std::array<std::uint8_t, 32> wire{};
  const std::size_t n = rac::val::encode_frame(data, wire);
  rac::val::FrameDecoder decoder;
  bool framed = false;
  for (std::size_t i = 0; i < n; ++i) {
    framed = decoder.feed(wire[i]) == rac::val::FrameDecoder::Event::kFrame;
  }
  const bool val_ok = framed && decoder.frame().size() == data.size() && decoder.frame()[1] == 0x90;
  std::printf("%s (nnc %s, val %s)\n", nnc_ok && val_ok ? "ok" : "FAILED", nnc_ok ? "ok" : "no",
              val_ok ? "ok" : "no");
  return nnc_ok && val_ok ? 0 : 1;
}

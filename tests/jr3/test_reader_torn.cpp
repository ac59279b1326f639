// The reader's torn-read retry, the two mappings, and the memory map's layout.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/mapping.hpp"
#include "io/jr3/reader.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::jr3;

TEST(MemoryMap, OffsetsMatchTheComediLayout) {
  static_assert(offset::filter(3) == 0x00a8);
  static_assert(offset::count(6) == 0x00ed);
  static_assert(offset::transform(15) + 16 == kDataAreaWords);
  static_assert(kDataAreaBytes == 0xc00);
  EXPECT_EQ(offset::raw_data(1), 5u);  // raw_channels[1].raw_data
}

TEST(Reader, EmulatorStalledMidUpdateIsRetriedThenReportedAsFailed) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  const DataArea area(words.data());
  DspEmulator dsp(area);
  dsp.step(Wrench::Constant(1.0));
  Reader reader(area, 3);
  ASSERT_TRUE(reader.read_filter(0).has_value());
  area.store(offset::kEmulatorUpdateSeq,
             static_cast<std::uint16_t>(area.load(offset::kEmulatorUpdateSeq) + 1));
  EXPECT_FALSE(reader.read_filter(0).has_value());
  EXPECT_EQ(reader.torn_attempts(), 4u);  // 1 try + 3 retries
  EXPECT_EQ(reader.failed_reads(), 1u);
  area.store(offset::kEmulatorUpdateSeq,
             static_cast<std::uint16_t>(area.load(offset::kEmulatorUpdateSeq) + 1));
  const auto r = reader.read_filter(0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->wrench[0], 1.0, 0.002);
  EXPECT_FALSE(reader.read_filter(7).has_value());  // no filter 7
}

TEST(Reader, ConcurrentWriterNeverYieldsAMixedSampleAndTornReadsAreRetried) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  const DataArea area(words.data());
  DspEmulator dsp(area);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    std::uint64_t n = 0;
    while (!stop.load(std::memory_order_relaxed))
      dsp.step(Wrench::Constant(static_cast<double>(n++ % 20)));
  });
  Reader reader(area, 64);
  std::uint64_t mixed = 0;
  std::uint64_t reads = 0;
  for (; reads < 20'000'000 && (reader.torn_attempts() == 0 || reads < 100'000); ++reads) {
    FilterReading r;
    if (!reader.read_filter(0, r)) continue;
    // Same value on every axis: fx, fy share a full scale, and so do mx, my, mz.
    if (r.wrench[0] != r.wrench[1] || r.wrench[3] != r.wrench[4] || r.wrench[4] != r.wrench[5])
      ++mixed;
  }
  stop.store(true);
  writer.join();
  EXPECT_EQ(mixed, 0u);
  EXPECT_GT(reader.torn_attempts(), 0u) << "after " << reads << " reads";
}

TEST(Mapping, PciResourceFileIsMappedAtTheSensorsDataArea) {
  rac::test::TempDir dir;
  const auto path = (dir / "resource0").string();
  {
    std::ofstream f(path, std::ios::binary);
    std::vector<char> zeros(2 * kPciSensorBlockBytes, 0);
    f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  {
    MappedArea m = map_pci_area(path, 1);
    DspEmulator dsp(m.area);
    dsp.step(Wrench::Constant(2.0));
  }
  std::ifstream f(path, std::ios::binary);
  f.seekg(static_cast<std::streamoff>(pci_data_area_offset(1) + 4 * offset::kCount1));
  std::uint32_t count1 = 0;
  f.read(reinterpret_cast<char*>(&count1), sizeof count1);
  EXPECT_EQ(count1, 1u);
  f.seekg(static_cast<std::streamoff>(pci_data_area_offset(1) + 4 * offset::kModelNo));
  std::uint32_t model = 0;
  f.read(reinterpret_cast<char*>(&model), sizeof model);
  EXPECT_EQ(model, DspConfig{}.model_no);
  EXPECT_THROW(map_pci_area(path, 2), rac::rt::SharedMemoryError);  // file too small
  EXPECT_THROW(map_pci_area(path, 4), std::invalid_argument);
  EXPECT_THROW(map_pci_area((dir / "missing").string(), 0), rac::rt::SharedMemoryError);
  EXPECT_EQ(pci_resource_path("0000:03:00.0"), "/sys/bus/pci/devices/0000:03:00.0/resource0");
}

TEST(Mapping, SimAreaIsSharedBetweenCreatorAndOpener) {
  const auto name = rac::rt::unique_shm_name("jr3-area");
  MappedArea created = create_sim_area(name);
  MappedArea opened = open_sim_area(name);
  created.area.store(offset::kCount1, 77);
  EXPECT_EQ(opened.area.load(offset::kCount1), 77);
  EXPECT_THROW(create_sim_area(name), rac::rt::SharedMemoryError);
}

}  // namespace

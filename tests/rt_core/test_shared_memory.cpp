#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>

#include "rt/core/shared_memory.hpp"
#include "tests/support/temp_dir.hpp"

using rac::rt::Mapping;
using rac::rt::SharedMemoryError;

TEST(SharedMemory, CreateOpenShareBytesAndUnlinkOnDestruction) {
  const std::string name = rac::rt::unique_shm_name("test");
  {
    Mapping owner = Mapping::create_shm(name, 4096);
    Mapping other = Mapping::open_shm(name, 4096);
    std::memcpy(owner.data(), "jr3", 4);
    EXPECT_STREQ(static_cast<const char*>(other.data()), "jr3");
    EXPECT_THROW(Mapping::create_shm(name, 4096), SharedMemoryError);  // exclusive
  }
  EXPECT_THROW(Mapping::open_shm(name, 4096), SharedMemoryError);  // gone
}

// A process killed before it unlinked its area leaves the name behind; when its pid comes round
// again the next name must not be that one (a stress run's cellsim failed on
// "shm_open(/rac-clock-8285-1, create): File exists").
TEST(SharedMemory, ANameLeftByADeadProcessWithThisPidIsNotHandedOutAgain) {
  const std::string first = rac::rt::unique_shm_name("stale");
  const auto dash = first.rfind('-');
  const std::string next =
      first.substr(0, dash + 1) + std::to_string(std::stoul(first.substr(dash + 1)) + 1);
  Mapping left_behind = Mapping::create_shm(next, 64);
  const std::string name = rac::rt::unique_shm_name("stale");
  EXPECT_NE(name, next);
  EXPECT_NO_THROW(Mapping::create_shm(name, 64)) << name;
}

TEST(SharedMemory, OpenRejectsASegmentThatIsTooSmall) {
  const std::string name = rac::rt::unique_shm_name("small");
  Mapping owner = Mapping::create_shm(name, 64);
  try {
    (void)Mapping::open_shm(name, 4096);
    FAIL() << "expected an error";
  } catch (const SharedMemoryError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
  }
}

TEST(SharedMemory, MapsAFileAtAnUnalignedOffset) {
  rac::test::TempDir dir;
  const auto path = dir / "resource0";
  {
    std::ofstream f(path, std::ios::binary);
    std::string bytes(10000, '\0');
    bytes[5000] = 'J';
    f << bytes;
  }
  Mapping m = Mapping::map_file(path.string(), 5000, 100);
  EXPECT_EQ(static_cast<const char*>(m.data())[0], 'J');
  EXPECT_THROW(Mapping::map_file(path.string(), 9950, 100), SharedMemoryError);
  EXPECT_THROW(Mapping::map_file((dir / "missing").string(), 0, 1), SharedMemoryError);
}

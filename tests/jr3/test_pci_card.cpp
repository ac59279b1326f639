// The checks before RAC touches a real JR3 card (io/jr3/mapping.hpp open_pci_sensor), on a
// fake sysfs tree: vendor/device files and a resource0 file of the card's size, as the kernel
// shows them. Each refusal names the configuration key and what was wrong.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/jr3/mapping.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using rac::jr3::Jr3CardError;

constexpr const char* kAddress = "0000:03:00.0";
constexpr const char* kKey = "sensor.pci_device";

class PciCard : public ::testing::Test {
 protected:
  // A PCI function with these ids and a resource0 big enough for `channels` sensors, whose
  // sensor-0 units word is `units`.
  void make_card(const std::string& vendor, const std::string& device, int channels,
                 std::uint16_t units = rac::jr3::kUnitsLbInLbMils) {
    const auto dir = dir_.path() / kAddress;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "vendor") << vendor << "\n";
    std::ofstream(dir / "device") << device << "\n";
    const std::size_t bytes =
        rac::jr3::pci_data_area_offset(channels - 1) + rac::jr3::kDataAreaBytes;
    std::string image(bytes, '\0');
    const std::size_t at = rac::jr3::pci_data_area_offset(0) + 4 * rac::jr3::offset::kUnits;
    image[at] = static_cast<char>(units & 0xff);
    image[at + 1] = static_cast<char>(units >> 8);
    std::ofstream(dir / "resource0", std::ios::binary) << image;
  }
  std::string refusal(int sensor = 0) {
    try {
      (void)rac::jr3::open_pci_sensor(kAddress, sensor, kKey, dir_.path());
    } catch (const Jr3CardError& e) {
      return e.what();
    }
    return "";
  }
  rac::test::TempDir dir_;
};

TEST_F(PciCard, AJr3ReceiverInLbOpens) {
  make_card("0x1762", "0x3112", 2);
  const auto area = rac::jr3::open_pci_sensor(kAddress, 1, kKey, dir_.path());
  EXPECT_TRUE(area.area.valid());
}

TEST_F(PciCard, AMissingDeviceNamesTheKey) {
  const std::string why = refusal();
  EXPECT_NE(why.find("sensor.pci_device = 0000:03:00.0"), std::string::npos) << why;
  EXPECT_NE(why.find("no such PCI device"), std::string::npos) << why;
}

TEST_F(PciCard, AnotherVendorIsRefusedBeforeAnythingIsMapped) {
  make_card("0x8086", "0x3112", 1);
  const std::string why = refusal();
  EXPECT_NE(why.find("vendor 0x8086"), std::string::npos) << why;
  EXPECT_NE(why.find("not a JR3 card"), std::string::npos) << why;
}

TEST_F(PciCard, AnUnknownJr3DeviceIsRefused) {
  make_card("0x1762", "0x9999", 1);
  EXPECT_NE(refusal().find("device 0x9999"), std::string::npos) << refusal();
}

TEST_F(PciCard, ASensorBeyondTheCardsChannelsIsRefused) {
  make_card("0x1762", "0x3111", 1);
  EXPECT_NE(refusal(1).find("has 1 channel"), std::string::npos) << refusal(1);
}

TEST_F(PciCard, ASensorNotInPoundsIsRefused) {
  make_card("0x1762", "0x3111", 1, /*units=*/1);
  const std::string why = refusal();
  EXPECT_NE(why.find("units code 1"), std::string::npos) << why;
}

TEST_F(PciCard, AMalformedIdFileIsNamed) {
  make_card("banana", "0x3111", 1);
  EXPECT_NE(refusal().find("banana"), std::string::npos) << refusal();
}

TEST(Jr3Channels, ComediJr3PciDeviceTable) {
  EXPECT_EQ(rac::jr3::jr3_channels(0x3111), 1);
  EXPECT_EQ(rac::jr3::jr3_channels(0x1111), 1);
  EXPECT_EQ(rac::jr3::jr3_channels(0x3112), 2);
  EXPECT_EQ(rac::jr3::jr3_channels(0x3113), 3);
  EXPECT_EQ(rac::jr3::jr3_channels(0x3114), 4);
  EXPECT_EQ(rac::jr3::jr3_channels(0x0001), 0);
}

}  // namespace

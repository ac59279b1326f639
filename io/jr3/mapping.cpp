#include "io/jr3/mapping.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <utility>

namespace rac::jr3 {
namespace {
MappedArea wrap(rt::Mapping m) {
  MappedArea out{std::move(m), {}};
  out.area = DataArea(out.mapping.data());
  return out;
}
}  // namespace

MappedArea create_sim_area(const std::string& shm_name) {
  return wrap(rt::Mapping::create_shm(shm_name, kDataAreaBytes));
}

MappedArea open_sim_area(const std::string& shm_name) {
  return wrap(rt::Mapping::open_shm(shm_name, kDataAreaBytes));
}

MappedArea map_pci_area(const std::string& resource_path, int sensor) {
  if (sensor < 0 || sensor > 3) {
    throw std::invalid_argument("JR3 sensor index " + std::to_string(sensor) +
                                " is out of range 0..3 (" + resource_path + ")");
  }
  return wrap(rt::Mapping::map_file(resource_path, pci_data_area_offset(sensor), kDataAreaBytes));
}

std::string pci_resource_path(const std::string& pci_address) {
  return "/sys/bus/pci/devices/" + pci_address + "/resource0";
}

int jr3_channels(std::uint16_t device) noexcept {
  switch (device) {
    case 0x1111:  // 1 channel, newer card
    case 0x3111:
      return 1;
    case 0x3112:
      return 2;
    case 0x3113:
      return 3;
    case 0x3114:
      return 4;
    default:
      return 0;
  }
}

namespace {

std::string hex4(unsigned v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", v);
  return buf;
}

// A sysfs id file holds "0x1762\n".
std::uint16_t read_id(const std::filesystem::path& file, const std::string& who) {
  std::ifstream in(file);
  std::string text;
  if (!(in >> text)) throw Jr3CardError(who + ": cannot read " + file.string());
  try {
    std::size_t used = 0;
    const unsigned long v = std::stoul(text, &used, 16);
    if (used != text.size() || v > 0xffff) throw std::invalid_argument(text);
    return static_cast<std::uint16_t>(v);
  } catch (const std::exception&) {
    throw Jr3CardError(who + ": " + file.string() + " holds \"" + text + "\", not a PCI id");
  }
}

}  // namespace

PciCardIdentity identify_pci_card(const std::string& pci_address, const std::string& config_key,
                                  const std::filesystem::path& sysfs_devices) {
  const std::string who = config_key + " = " + pci_address;
  const auto dir = sysfs_devices / pci_address;
  if (!std::filesystem::is_directory(dir)) {
    throw Jr3CardError(who + ": no such PCI device (" + dir.string() +
                       " does not exist; lspci -d 1762: lists JR3 cards)");
  }
  PciCardIdentity id;
  id.vendor = read_id(dir / "vendor", who);
  id.device = read_id(dir / "device", who);
  if (id.vendor != kJr3PciVendor) {
    throw Jr3CardError(who + ": vendor " + hex4(id.vendor) + " device " + hex4(id.device) +
                       " is not a JR3 card (vendor 0x1762)");
  }
  id.channels = jr3_channels(id.device);
  if (id.channels == 0) {
    throw Jr3CardError(who + ": JR3 device " + hex4(id.device) +
                       " is not a receiver RAC knows (0x1111, 0x3111..0x3114)");
  }
  return id;
}

MappedArea open_pci_sensor(const std::string& pci_address, int sensor,
                           const std::string& config_key,
                           const std::filesystem::path& sysfs_devices) {
  const std::string who = config_key + " = " + pci_address;
  const PciCardIdentity id = identify_pci_card(pci_address, config_key, sysfs_devices);
  if (sensor < 0 || sensor >= id.channels) {
    throw Jr3CardError(who + ": sensor " + std::to_string(sensor) + " but the card has " +
                       std::to_string(id.channels) + " channel(s)");
  }
  const auto resource = sysfs_devices / pci_address / "resource0";
  MappedArea area = [&] {
    try {
      return map_pci_area(resource.string(), sensor);
    } catch (const std::exception& e) {
      throw Jr3CardError(who + ": " + e.what() +
                         " (is the rac user in group rac, with the udev rule for resource0?)");
    }
  }();
  const std::uint16_t units = area.area.load(offset::kUnits);
  if (units != kUnitsLbInLbMils) {
    throw Jr3CardError(who + ": the sensor reports units code " + std::to_string(units) +
                       ", not lb / lb·in (0): RAC's limits and knowledge base are in lb; "
                       "reconfigure the sensor's units");
  }
  return area;
}

}  // namespace rac::jr3

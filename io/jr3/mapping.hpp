#pragma once
// The two ways a JR3 data area gets into our address space (one reader serves both):
//  1. simulation: a POSIX shm segment of kDataAreaBytes that the simulated DSP (jr3sim, or the
//     cell simulator embedding DspEmulator) creates, and the controller opens;
//  2. hardware: the receiver card's PCI memory resource through sysfs
//     (/sys/bus/pci/devices/<addr>/resource0), mapped at the data area of sensor n:
//     n · kPciSensorBlockBytes + kPciDataAreaOffset (comedi jr3_pci's layout). The same call
//     works on a plain file of the right size, which is how it is tested without root.
// Setup-time only (allocates, makes syscalls). Each mapping unmaps on destruction; the
// creator of an shm segment also unlinks its name.
//
// A real card (open_pci_sensor) is checked before anything is written to it: the PCI vendor
// and device ids must be a JR3 receiver's (vendor 0x1762; devices 0x3111..0x3114, 0x1111 as
// comedi's jr3_pci lists them), the sensor index within its channels, and the DSP's units word
// lb / lb·in (the controller's limits and knowledge base are in lb; any other unit is
// refused, not converted). Every error names the configuration key that gave the address.
//
// Firmware and access (docs in README "On a PREEMPT_RT host"): the card's DSPs run only after
// their firmware is loaded, which the kernel's comedi jr3_pci driver does at probe time
// (jr3pci.idm from linux-firmware; `modprobe jr3_pci`); its data area is then live and RAC
// maps the BAR (resource0) through sysfs. That file is root's: a udev rule gives it to group
// rac (config/deploy/99-rac-serial.rules has the line), so the `rac` user maps it unprivileged.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/jr3/data_area.hpp"
#include "rt/core/shared_memory.hpp"

namespace rac::jr3 {

/// A mapping together with the data area view into it. Move-only.
struct MappedArea {
  rt::Mapping mapping;
  DataArea area;
};

/// Creates the simulated DSP's segment (zero-filled). @throw rt::SharedMemoryError (also when
/// the name exists already).
MappedArea create_sim_area(const std::string& shm_name);
/// Opens an existing simulated DSP's segment. @throw rt::SharedMemoryError
MappedArea open_sim_area(const std::string& shm_name);

/// Byte offset of sensor `sensor`'s data area in the card's resource0.
constexpr std::size_t pci_data_area_offset(int sensor) {
  return static_cast<std::size_t>(sensor) * kPciSensorBlockBytes + kPciDataAreaOffset;
}
/// Maps sensor `sensor` (0..3) of a card's resource file (sysfs resource0, or a plain file).
/// @throw rt::SharedMemoryError when the file is missing, too small or cannot be mapped;
///        std::invalid_argument when sensor is out of 0..3.
MappedArea map_pci_area(const std::string& resource_path, int sensor = 0);
/// "/sys/bus/pci/devices/<address>/resource0" for a PCI address like "0000:03:00.0".
std::string pci_resource_path(const std::string& pci_address);

/// A card that is not, or not usable as, the JR3 receiver the configuration names.
class Jr3CardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint16_t kJr3PciVendor = 0x1762;

/// What sysfs says about the PCI function at an address.
struct PciCardIdentity {
  std::uint16_t vendor = 0;
  std::uint16_t device = 0;
  int channels = 0;  // sensors the receiver serves (0: not a JR3 receiver)
};

/// Channels of a JR3 receiver with this device id (comedi jr3_pci's table), 0 if none.
[[nodiscard]] int jr3_channels(std::uint16_t device) noexcept;

/// Reads `sysfs_devices`/ADDRESS/{vendor,device}. @throw Jr3CardError ("sensor.pci_device =
/// 0000:03:00.0: no such PCI device (...)", "... is vendor 0x8086, not JR3 (0x1762)", ...)
/// where `config_key` names the setting that gave the address.
[[nodiscard]] PciCardIdentity identify_pci_card(
    const std::string& pci_address, const std::string& config_key,
    const std::filesystem::path& sysfs_devices = "/sys/bus/pci/devices");

/// The checked way to a real card: identify_pci_card, the sensor index within its channels,
/// map resource0, and a units word of lb / lb·in. @throw Jr3CardError naming `config_key`
MappedArea open_pci_sensor(const std::string& pci_address, int sensor,
                           const std::string& config_key,
                           const std::filesystem::path& sysfs_devices = "/sys/bus/pci/devices");

}  // namespace rac::jr3

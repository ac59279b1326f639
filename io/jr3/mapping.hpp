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

}  // namespace rac::jr3

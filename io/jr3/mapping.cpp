#include "io/jr3/mapping.hpp"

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

}  // namespace rac::jr3

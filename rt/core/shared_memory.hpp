#pragma once
// RAII mappings of shared memory: POSIX shm segments (the simulated JR3 DSP, the simulated
// clock) and plain files (the JR3 PCI resource through sysfs, or a test file of that size).
// Setup-time only: these calls allocate and make syscalls; never call them on an RT thread.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rac::rt {

/// Failure to create, open or map shared memory. what() names the object and the OS reason.
class SharedMemoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An mmap'ed region. Move-only; unmaps on destruction, and unlinks the shm name if it owns it.
class Mapping {
 public:
  Mapping() = default;
  Mapping(Mapping&& other) noexcept;
  Mapping& operator=(Mapping&& other) noexcept;
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  ~Mapping();

  /// Creates a new POSIX shm object `name` ("/rac-..."), sized and zero-filled; the returned
  /// mapping owns the name and unlinks it when destroyed. @throw SharedMemoryError (also when
  /// the name already exists: two simulators must never share one segment by accident).
  static Mapping create_shm(const std::string& name, std::size_t size);

  /// Opens an existing shm object read-write. @throw SharedMemoryError when it does not exist
  /// or is smaller than `size`.
  static Mapping open_shm(const std::string& name, std::size_t size);

  /// Maps `size` bytes of a file at `offset` (a multiple of the page size is not required).
  /// Used for /sys/bus/pci/devices/<addr>/resource0 and for tests against a plain file.
  /// @throw SharedMemoryError when the file is missing, too small, or cannot be mapped.
  static Mapping map_file(const std::string& path, std::size_t offset, std::size_t size);

  [[nodiscard]] void* data() const noexcept { return data_; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] bool valid() const noexcept { return data_ != nullptr; }

 private:
  Mapping(void* base, std::size_t base_len, void* data, std::size_t size, std::string name,
          bool owns_name) noexcept;
  void reset() noexcept;

  void* base_ = nullptr;  // what mmap returned (page aligned)
  std::size_t base_len_ = 0;
  void* data_ = nullptr;  // base_ + offset within the page
  std::size_t size_ = 0;
  std::string name_;
  bool owns_name_ = false;
};

/// A name no other process or test on this machine uses: "/rac-<what>-<pid>-<counter>", the
/// counter stepped past any name a dead process with the same pid left behind.
std::string unique_shm_name(const std::string& what);

}  // namespace rac::rt

#include "rt/core/shared_memory.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <utility>

namespace rac::rt {
namespace {

std::string os_reason(int err) { return std::strerror(err); }

// Closes a descriptor when it leaves scope, so a throwing path never leaks it.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

Mapping::Mapping(void* base, std::size_t base_len, void* data, std::size_t size, std::string name,
                 bool owns_name) noexcept
    : base_(base),
      base_len_(base_len),
      data_(data),
      size_(size),
      name_(std::move(name)),
      owns_name_(owns_name) {}

Mapping::Mapping(Mapping&& other) noexcept { *this = std::move(other); }

Mapping& Mapping::operator=(Mapping&& other) noexcept {
  if (this != &other) {
    reset();
    base_ = std::exchange(other.base_, nullptr);
    base_len_ = std::exchange(other.base_len_, 0);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    name_ = std::move(other.name_);
    owns_name_ = std::exchange(other.owns_name_, false);
  }
  return *this;
}

Mapping::~Mapping() { reset(); }

void Mapping::reset() noexcept {
  if (base_ != nullptr) ::munmap(base_, base_len_);
  if (owns_name_ && !name_.empty()) ::shm_unlink(name_.c_str());
  base_ = data_ = nullptr;
  base_len_ = size_ = 0;
  owns_name_ = false;
}

Mapping Mapping::create_shm(const std::string& name, std::size_t size) {
  const int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0660);
  if (fd < 0) {
    const int err = errno;
    throw SharedMemoryError("shm_open(" + name + ", create): " + os_reason(err));
  }
  FdGuard guard{fd};
  if (::ftruncate(fd, static_cast<off_t>(size)) != 0) {
    const int err = errno;
    ::shm_unlink(name.c_str());
    throw SharedMemoryError("ftruncate(" + name + "): " + os_reason(err));
  }
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) {
    const int err = errno;
    ::shm_unlink(name.c_str());
    throw SharedMemoryError("mmap(" + name + "): " + os_reason(err));
  }
  return Mapping(p, size, p, size, name, true);
}

Mapping Mapping::open_shm(const std::string& name, std::size_t size) {
  const int fd = ::shm_open(name.c_str(), O_RDWR, 0);
  if (fd < 0) {
    const int err = errno;
    throw SharedMemoryError("shm_open(" + name + "): " + os_reason(err));
  }
  FdGuard guard{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) < size) {
    throw SharedMemoryError("shm " + name + " is smaller than the expected " +
                            std::to_string(size) + " bytes");
  }
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) {
    const int err = errno;
    throw SharedMemoryError("mmap(" + name + "): " + os_reason(err));
  }
  return Mapping(p, size, p, size, name, false);
}

Mapping Mapping::map_file(const std::string& path, std::size_t offset, std::size_t size) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw SharedMemoryError("open(" + path + "): " + os_reason(err));
  }
  FdGuard guard{fd};
  struct stat st {};
  // sysfs resource files report their size; a regular test file must be large enough.
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) < offset + size) {
    throw SharedMemoryError(path + " is smaller than offset " + std::to_string(offset) + " + " +
                            std::to_string(size) + " bytes");
  }
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t base_off = offset - offset % page;
  const std::size_t len = size + (offset - base_off);
  void* p =
      ::mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_SHARED, fd, static_cast<off_t>(base_off));
  if (p == MAP_FAILED) {
    const int err = errno;
    throw SharedMemoryError("mmap(" + path + "): " + os_reason(err));
  }
  return Mapping(p, len, static_cast<char*>(p) + (offset - base_off), size, path, false);
}

std::string unique_shm_name(const std::string& what) {
  static std::atomic<unsigned> counter{0};
  const std::string prefix = "/rac-" + what + "-" + std::to_string(::getpid()) + "-";
  for (;;) {
    std::string name = prefix + std::to_string(counter.fetch_add(1));
    // A process killed before it unlinked its area leaves the name behind, and pids are
    // reused: skip a name that exists rather than hand out one whose create must fail.
    const int fd = ::shm_open(name.c_str(), O_RDONLY, 0);
    if (fd >= 0) {
      ::close(fd);
      continue;
    }
    if (errno != EACCES) return name;  // ENOENT: free (anything else: the create names it)
  }
}

}  // namespace rac::rt

# Third-party dependencies, all from Debian packages (scripts/setup installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)

# moodycamel queues: Debian ships bare headers without CMake or pkg-config files.
find_path(READERWRITERQUEUE_INCLUDE_DIR readerwriterqueue.h PATH_SUFFIXES readerwriterqueue REQUIRED)
find_path(CONCURRENTQUEUE_INCLUDE_DIR concurrentqueue.h PATH_SUFFIXES concurrentqueue REQUIRED)
add_library(rac_moodycamel INTERFACE)
target_include_directories(rac_moodycamel SYSTEM INTERFACE ${READERWRITERQUEUE_INCLUDE_DIR}
                                                           ${CONCURRENTQUEUE_INCLUDE_DIR})

# toml++ (config files), CLI11 (command lines), spdlog (logging, never on a real-time thread).
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(spdlog 1.10 REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
# libsystemd: the daemon's sd_notify (READY, WATCHDOG) under systemd's Type=notify.
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# nlohmann/json: reports and status documents (never on a real-time thread).
find_package(nlohmann_json 3 REQUIRED)

if(RAC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(RAC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

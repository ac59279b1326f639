# rac_cli: what every RAC tool's command line shares (--version, exit codes, --help footer,
# defaults shown, logs on stderr). Header-only; the version header is generated at configure time.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/cli/version.hpp @ONLY)
add_library(rac_cli INTERFACE)
target_include_directories(rac_cli INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(rac_cli INTERFACE CLI11::CLI11)

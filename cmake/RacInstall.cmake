# What `cmake --install` and the Debian package (scripts/package, CPack) put where. One place
# for every install rule; the targets are defined in their folders.
#
#   PREFIX/bin/                 the tools (rac finds cellsim next to itself)
#   PREFIX/etc/rac/             rac.toml, cell/, kb/, campaigns/, profiles/   (conffiles)
#                               -- for the /usr prefix (the package) that is /etc/rac
#   PREFIX/lib/systemd/system/  rac.service; lib/sysusers.d/rac.conf (the `rac` user);
#   PREFIX/lib/udev/rules.d/    99-rac-serial.rules; etc/security/limits.d/99-rac-limits.conf
#   PREFIX/share/doc/rac/       README, conventions, the report schema
#   PREFIX/include/rac/, PREFIX/lib/cmake/rac/   rac_nnc, rac_io_val for find_package(rac)
#
# The etc rule ("a /usr prefix keeps its configuration in the sibling /etc") is applied at
# install time, so `cmake --install --prefix P`, DESTDIR installs and CPack's staging all get it;
# the tools find their configuration by the same rule (cli/install_paths.hpp).
include(CMakePackageConfigHelpers)
# `install`/cpack install what is built; they do not first build everything (tests, benchmarks).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(RAC_TOOLS rac rac-latency rac-console rac-nnc cellsim jr3sim valsim)
foreach(tool IN LISTS RAC_TOOLS)
  target_link_libraries(${tool} PRIVATE rac_cli)  # --version, exit codes (cli/cli.hpp)
endforeach()
install(TARGETS ${RAC_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The etc directory of the prefix being installed into (DESTDIR is added by file(INSTALL)).
set(rac_etc_of_prefix [[
  if(CMAKE_INSTALL_PREFIX MATCHES "/usr/?$")
    get_filename_component(rac_etc "${CMAKE_INSTALL_PREFIX}/../etc" ABSOLUTE)
  else()
    set(rac_etc "${CMAKE_INSTALL_PREFIX}/etc")
  endif()
]])
install(CODE "${rac_etc_of_prefix}
  file(INSTALL \"${PROJECT_SOURCE_DIR}/config/\" DESTINATION \"\${rac_etc}/rac\"
       PATTERN deploy EXCLUDE)
  file(INSTALL \"${PROJECT_SOURCE_DIR}/config/deploy/99-rac-limits.conf\"
       DESTINATION \"\${rac_etc}/security/limits.d\")" COMPONENT runtime)

set(RAC_DEPLOY ${PROJECT_SOURCE_DIR}/config/deploy)
install(FILES ${RAC_DEPLOY}/rac.service DESTINATION lib/systemd/system COMPONENT runtime)
install(FILES ${RAC_DEPLOY}/rac.sysusers RENAME rac.conf DESTINATION lib/sysusers.d COMPONENT runtime)
install(FILES ${RAC_DEPLOY}/99-rac-serial.rules DESTINATION lib/udev/rules.d COMPONENT runtime)
install(FILES README.md LICENSE docs/CONVENTIONS.md docs/report.schema.json
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

# Libraries for other CMake projects: find_package(rac) then rac::rac_nnc / rac::rac_io_val.
set(RAC_EXPORTED rac_nnc rac_io_val rac_rt_core rac_moodycamel rac_warnings)
install(TARGETS ${RAC_EXPORTED} EXPORT racTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rac)
foreach(dir rt/core nnc io/val)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rac/${dir}
          COMPONENT development FILES_MATCHING PATTERN "*.hpp" PATTERN tools EXCLUDE PATTERN sim EXCLUDE)
endforeach()
set(RAC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rac)
install(EXPORT racTargets NAMESPACE rac:: DESTINATION ${RAC_CMAKE_DIR} COMPONENT development)
configure_package_config_file(cmake/racConfig.cmake.in ${PROJECT_BINARY_DIR}/racConfig.cmake
                              INSTALL_DESTINATION ${RAC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/racConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/racConfig.cmake ${PROJECT_BINARY_DIR}/racConfigVersion.cmake
        DESTINATION ${RAC_CMAKE_DIR} COMPONENT development)

include(cmake/RacPackage.cmake)

# The Debian package (`scripts/package`, or `cpack -G DEB` in a build folder): everything
# RacInstall.cmake installs, under /usr with the configuration in /etc/rac as conffiles.
# The maintainer scripts create the `rac` user (sysusers.d) and reload systemd and udev; they
# never enable or start the service (the operator decides when the cell may move).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rac)
set(CPACK_PACKAGE_VENDOR "RAC project")
set(CPACK_PACKAGE_CONTACT "RAC project <rac@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "RAC, the Robotic Assembly Controller (force-guided peg-in-hole)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)

# conffiles: every file the package puts under /etc.
file(GLOB_RECURSE rac_config_files RELATIVE ${PROJECT_SOURCE_DIR}/config ${PROJECT_SOURCE_DIR}/config/*)
list(FILTER rac_config_files EXCLUDE REGEX "^deploy/")
list(TRANSFORM rac_config_files PREPEND /etc/rac/)
list(APPEND rac_config_files /etc/security/limits.d/99-rac-limits.conf)
list(JOIN rac_config_files "\n" rac_conffiles)
set(rac_control ${PROJECT_BINARY_DIR}/debian)
file(WRITE ${rac_control}/conffiles "${rac_conffiles}\n")
configure_file(${PROJECT_SOURCE_DIR}/config/deploy/postinst ${rac_control}/postinst COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${rac_control}/conffiles;${rac_control}/postinst")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)

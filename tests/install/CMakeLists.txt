# The product as a user meets it: the Debian package built with CPack, unpacked into a scratch
# root and run from there (no source tree), a DESTDIR install into another prefix, and a CMake
# project that find_package(rac)s the unpacked package. Label `install`.
# Only a plain build is a product: a sanitizer build's libraries need the sanitizer runtime, so
# the find_package consumer (built without it) could not link them.
if(NOT RAC_SANITIZE STREQUAL "")
  return()
endif()
add_test(NAME rac_install_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(rac_install_package PROPERTIES LABELS "install" TIMEOUT 900)

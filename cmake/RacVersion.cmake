# The software's identity: the project version (project() above) and the git revision the
# build was configured from (cli/version.hpp, `TOOL --version`, every report). Read at configure
# time; "unknown" outside a git checkout (a source tarball).
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE RAC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rac_git_result ERROR_QUIET)
if(NOT rac_git_result EQUAL 0 OR RAC_GIT_REVISION STREQUAL "")
  set(RAC_GIT_REVISION "unknown")
endif()
message(STATUS "RAC ${PROJECT_VERSION}, git ${RAC_GIT_REVISION}")

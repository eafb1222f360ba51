# The installed toolkit (ctest -L cli): `cmake --install` into a fresh prefix, then the installed
# `lightrocks check`, `lightrocks verify --help` (the sibling executable found in PREFIX/bin) and
# generated C++ compiled against the installed run-time header. With -DALONE=ON instead: a
# `lightrocks` copied without `lightrocks-verify` says which file it looked for, and where.
#
#   cmake -DBUILD_DIR=… -DSOURCE_DIR=… -DWORK_DIR=… -DCXX=… [-DALONE=ON] -P install_test.cmake

foreach(variable BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "install_test.cmake needs -D${variable}=…")
  endif()
endforeach()

# Runs a command; fails the test unless it exits with `expected`. Leaves its output in `output`.
function(run_expecting expected)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE status
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT "${status}" STREQUAL "${expected}")
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "`${command}` exited with ${status}, expected ${expected}:\n${out}${err}")
  endif()
  set(output "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_in text what)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected `${what}` in:\n${text}")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

if(ALONE)
  # The executable copied alone: `check` works, the kinematic commands say what is missing.
  file(COPY "${BUILD_DIR}/cli/lightrocks" DESTINATION "${WORK_DIR}")
  run_expecting(0 "${WORK_DIR}/lightrocks" check models/assembly/screwing -I models)
  foreach(command "verify;--help" "simulate;--help" "report;--help" "robot;acm;--help"
                  "analyze;--workcell;models/cells/ScrewCell.workcell")
    run_expecting(2 "${WORK_DIR}/lightrocks" ${command})
    list(GET command 0 name)
    expect_in("${output}" "lightrocks: error: `${name}` is run by `lightrocks-verify`, which is not "
                          "beside this executable: ${WORK_DIR}/lightrocks-verify\n")
    expect_in("${output}" "help: install both executables into one folder")
  endforeach()
  return()
endif()

set(prefix "${WORK_DIR}/prefix")
run_expecting(0 "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(file bin/lightrocks bin/lightrocks-verify include/lightrocks/runtime.h)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "`cmake --install` did not install ${file} into ${prefix}")
  endif()
endforeach()

run_expecting(0 "${prefix}/bin/lightrocks" check models/assembly/screwing -I models)
expect_in("${output}" ": 0 errors, 0 warnings")
# `verify` is run by the installed sibling: its own options, not `lightrocks`'s list.
run_expecting(0 "${prefix}/bin/lightrocks" verify --help)
expect_in("${output}" "Usage: lightrocks verify [OPTIONS]")
expect_in("${output}" "--workcell")
run_expecting(1 "${prefix}/bin/lightrocks" verify --workcell models/examples/faulty/cells/WrongMountCell.workcell
              models/examples/faulty/cells/WrongMountCell.workcell -I models)
expect_in("${output}" "error[LR610]")

# Generated C++ finds the installed run-time header as <lightrocks/runtime.h>.
if(DEFINED CXX)
  run_expecting(0 "${prefix}/bin/lightrocks" generate --target cpp -o "${WORK_DIR}/generated"
                -I models models/assembly/screwing)
  file(WRITE "${WORK_DIR}/use.cc" "#include \"lightrocks_robot_api.h\"\nint main() {}\n")
  run_expecting(0 "${CXX}" -std=c++20 -fsyntax-only -I "${prefix}/include" -I "${WORK_DIR}/generated"
                "${WORK_DIR}/use.cc")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")

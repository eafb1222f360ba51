cmake_minimum_required(VERSION 3.22)
project(lightrocks VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(LR_WERROR "Treat compiler warnings as errors" OFF)
option(LR_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(LR_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(LR_ONLY_FRONTEND_ANALYSIS "Build only frontend, analysis, reports, cli and their tests" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(LR_WERROR)
  add_compile_options(-Werror)
endif()
if(LR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan Eigen would align its heap blocks by hand, while the prebuilt OMPL frees the ones
  # of the template instances it shares with us with plain `free`: keep Eigen's default.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest REQUIRED)
find_package(tomlplusplus REQUIRED)

enable_testing()

add_subdirectory(frontend)
add_subdirectory(analysis)
add_subdirectory(verification)
add_subdirectory(sim)
add_subdirectory(reports)
add_subdirectory(cli)
add_subdirectory(tests)
add_subdirectory(bench)

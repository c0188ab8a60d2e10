cmake_minimum_required(VERSION 3.16)
project(spf VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Rebuilds after a branch switch or in a second checkout are much faster with ccache.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(MRPT 2.5 REQUIRED COMPONENTS maps obs slam topography)
find_package(GDAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizer builds (scripts/sanitize.sh, scripts/fuzz.sh): everything with AddressSanitizer and
# UndefinedBehaviorSanitizer; SPF_FUZZ adds libFuzzer's coverage and the harnesses of
# tests/fuzz (clang only).
option(SPF_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(SPF_FUZZ "Also build the libFuzzer harnesses of tests/fuzz (clang; implies SPF_SANITIZE)" OFF)
if(SPF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPF_FUZZ needs clang (CXX=clang++)")
  endif()
  set(SPF_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SPF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # The sanitizer runtime as shared libraries: a test that preloads libspf.so into a program
  # built without sanitizers (MRPT's pf-localization) preloads them first.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(runtimes libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)  # UBSan's handlers included
  else()
    set(runtimes libasan.so libubsan.so)
  endif()
  set(SPF_SANITIZER_RUNTIME "")
  foreach(rt ${runtimes})
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${rt}
      OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    string(APPEND SPF_SANITIZER_RUNTIME "${path} ")
  endforeach()
endif()

add_subdirectory(libspf)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(SPF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

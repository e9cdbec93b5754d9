cmake_minimum_required(VERSION 3.25)
project(mcrt VERSION 0.5.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MCRT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCRT_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
if(MCRT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# Link-time optimization: the path tracer's hot loop calls across libraries (lights, BSDFs,
# ray offsets, the film), and inlining those calls is worth about 8 % of render time. Off for
# the sanitizer and fuzzer builds, where it only slows the build and blurs the reports.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT MCRT_SANITIZE AND NOT MCRT_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT MCRT_IPO_SUPPORTED OUTPUT MCRT_IPO_ERROR)
  if(MCRT_IPO_SUPPORTED)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "No link-time optimization: ${MCRT_IPO_ERROR}")
  endif()
endif()

# Profile-guided optimization (scripts/build.sh): a build with MCRT_PROFILE_GENERATE writes GCC's
# profile of its runs there, one with MCRT_PROFILE_USE compiles with it. Each names profiles
# relative to its own build folder, so the two folders' profiles match. A profile older than
# an edited source only warns (coverage-mismatch), so a plain rebuild still works.
set(MCRT_PROFILE_GENERATE "" CACHE PATH "write a GCC profile of this build's runs to this folder")
set(MCRT_PROFILE_USE "" CACHE PATH "optimize with the GCC profile in this folder")
if(MCRT_PROFILE_GENERATE)
  add_compile_options(-fprofile-generate=${MCRT_PROFILE_GENERATE} -fprofile-prefix-path=${CMAKE_BINARY_DIR})
  add_link_options(-fprofile-generate=${MCRT_PROFILE_GENERATE})
elseif(MCRT_PROFILE_USE)
  # partial-training: code the training did not run is optimized as without a profile, not
  # for size. Test sources have no profile at all.
  add_compile_options(-fprofile-use=${MCRT_PROFILE_USE} -fprofile-prefix-path=${CMAKE_BINARY_DIR}
                      -fprofile-partial-training -Wno-missing-profile -Wno-error=coverage-mismatch)
endif()
if(MCRT_PROFILE_GENERATE OR MCRT_PROFILE_USE)
  # With a profile, GCC 12 inlines std::string's copies further at link time and then warns of
  # reads and writes past them that cannot happen (a string literal pushed into a vector,
  # nlohmann::json's exception names). The sanitizer build still checks such accesses.
  add_link_options(-Wno-stringop-overread -Wno-stringop-overflow)
endif()

find_package(PkgConfig REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
# Debian's OpenImageIO CMake config names OpenCV's include directory; pkg-config does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

enable_testing()
include(GoogleTest)

add_subdirectory(renderer)

cmake_minimum_required(VERSION 3.22)
project(strata VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# The lean build (core + nodes + raw volume I/O) is what travels to machines without our packages.
option(STRATA_WITH_OIIO "Image formats (EXR, PNG, HDR environments) through OpenImageIO" ON)
option(STRATA_WITH_ITK "Medical volume formats (NIfTI, NRRD, MetaImage) through ITK" ON)
option(STRATA_BUILD_TESTS "Build the test suite" ON)
option(STRATA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRATA_FUZZ "libFuzzer targets (tests/fuzz; clang, with STRATA_SANITIZE)" OFF)

add_compile_options(-Wall -Wextra)
if(STRATA_SANITIZE)
  # Any undefined behaviour aborts (not just a message), so a finding fails its test.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STRATA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STRATA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage for libFuzzer in every library the targets link; the targets add the fuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(yaml-cpp REQUIRED)
# libyaml: its parser events carry start and end marks, which saving in place needs. Optional
# so the lean build travels without it: saving then writes the saver's own layout and says why.
pkg_check_modules(LIBYAML IMPORTED_TARGET yaml-0.1)
if(NOT LIBYAML_FOUND AND STRATA_BUILD_TESTS)
  message(FATAL_ERROR "libyaml (libyaml-dev) is needed by the tests: bash scripts/setup.sh")
endif()
find_package(glm REQUIRED)
find_package(ZLIB REQUIRED)

if(STRATA_WITH_ITK)
  # ITKIOGDCM is DICOM (Debian's ITK carries it; it must be asked for by name).
  find_package(ITK REQUIRED COMPONENTS ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKIOGDCM)
endif()

set(STRATA_SHADER_DIR "${CMAKE_CURRENT_SOURCE_DIR}/shaders")

add_subdirectory(core)
add_subdirectory(nodes)
add_subdirectory(app)
if(STRATA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(STRATA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

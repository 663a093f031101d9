cmake_minimum_required(VERSION 3.20)
project(fba VERSION 0.1.0 DESCRIPTION "MPEG-4 Face and Body Animation codec and player" LANGUAGES CXX)

option(FBA_BUILD_TESTS "Build the GoogleTest suite (CTest)" ON)
option(FBA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FBA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FBA_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

# Debian packages only (see README: libglm-dev, libtinygltf-dev, libstb-dev,
# nlohmann-json3-dev, zlib1g-dev, libgtest-dev, libbenchmark-dev).
find_package(glm REQUIRED)
find_package(ZLIB REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Threads REQUIRED)

add_library(fba_warnings INTERFACE)
target_compile_options(fba_warnings INTERFACE -Wall -Wextra -Wshadow)

if(FBA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FBA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FBA_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(fba)
add_subdirectory(codec)
add_subdirectory(player)

if(FBA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install: libraries, headers under include/fba/{fba,codec,player}, CMake package.
include(CMakePackageConfigHelpers)
install(TARGETS fba_core fba_codec fba_player fba_warnings EXPORT fbaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fba)
install(TARGETS fbaplayer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir fba codec player)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fba/${dir} FILES_MATCHING PATTERN "*.h"
    PATTERN cli EXCLUDE)  # player/cli/ is the executable's, not the library's
endforeach()
install(EXPORT fbaTargets NAMESPACE fba:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fba)
configure_package_config_file(cmake/fbaConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fbaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fba)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fbaConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fbaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fbaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fba)

cmake_minimum_required(VERSION 3.25)
project(afterglow LANGUAGES CXX)

# Compiler cache (./run installs ccache): a fresh clone at a path built before, and the three
# presets ./run test builds, rebuild in seconds instead of minutes on a 2-core machine.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Unity build: each batch of 8 sources compiles as one translation unit, so the headers every file
# pulls in (nlohmann/json, fmt, glm, Vulkan, gtest) are parsed and their templates instantiated
# once a batch instead of once a file. Measured on the 2-core dev box, Release from clean without
# ccache: 7.2 min (1085 s of compiler time) as single files, 2.3 min as batches of 8 (issue 40).
# Names at file scope must therefore be unique across files, anonymous namespaces included.
# -DCMAKE_UNITY_BUILD=OFF builds file by file (one edit then recompiles one file, not a batch).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Vulkan REQUIRED)
find_package(glslang REQUIRED)
find_package(SPIRV-Tools-opt REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(glm REQUIRED)
find_package(GTest REQUIRED)
find_package(embree 3 REQUIRED)
find_package(SDL2 REQUIRED)
find_library(IMGUI_LIB libimgui.a imgui REQUIRED)
# Dear ImGui's SDL2 and Vulkan back ends ship as sources in Debian's libimgui-dev; built as they are.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_sdl.cpp ${IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
target_include_directories(imgui_backends SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_compile_options(imgui_backends PRIVATE -w)
target_link_libraries(imgui_backends PUBLIC ${IMGUI_LIB} SDL2::SDL2 Vulkan::Vulkan)

# shaderc: Debian's shared libshaderc expects glslang from the executable; link it and
# glslang statically in one group (see DESIGN.md, toolchain facts).
find_library(SHADERC_COMBINED libshaderc_combined.a REQUIRED)
set(SHADERC_LIBS -Wl,--start-group ${SHADERC_COMBINED} glslang::glslang glslang::SPIRV
  glslang::HLSL glslang::MachineIndependent glslang::OSDependent glslang::GenericCodeGen
  glslang::OGLCompiler SPIRV-Tools-opt SPIRV-Tools-static -Wl,--end-group)

# -Wno-missing-field-initializers: Vulkan structs are zero-filled with `T x{sType}` on purpose.
set(WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

option(AFTERGLOW_FUZZ "build only the libFuzzer targets (clang)" OFF)
if(AFTERGLOW_FUZZ)
  # The parsers of outside input (core + asset + the viewer's script reader), with libFuzzer,
  # ASan and UBSan. See docs/robustness.md.
  file(GLOB FUZZ_LIB_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/asset/*.cpp src/app/viewer_script.cpp)
  set(FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
      -fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/fuzz/ubsan-ignore.txt)
  add_library(fuzz_parsers STATIC ${FUZZ_LIB_SOURCES})
  target_include_directories(fuzz_parsers PUBLIC src)
  target_include_directories(fuzz_parsers SYSTEM PUBLIC /usr/include/stb)
  target_compile_options(fuzz_parsers PUBLIC ${FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  target_compile_definitions(fuzz_parsers PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
  target_link_libraries(fuzz_parsers PUBLIC assimp::assimp OpenEXR::OpenEXR nlohmann_json::nlohmann_json spdlog::spdlog glm::glm minizip)
  foreach(t scene_json model image text_formats cube_lut)
    add_executable(fuzz_${t} fuzz/${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE ${FUZZ_FLAGS} -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${t} PRIVATE fuzz_parsers)
  endforeach()
  return()
endif()

# SPIR-V reflection: pipelines take their descriptor layouts from the shaders (gpu/reflection.h).
find_package(spirv_cross_c_shared REQUIRED)

file(GLOB_RECURSE LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER LIB_SOURCES EXCLUDE REGEX "src/app/main.cpp$|src/third_party/")
# Object files (not archived) so they resolve libimgui.a's references whatever the link order.
add_library(imgui_stb OBJECT src/third_party/imgui_stb.cpp)
target_include_directories(imgui_stb SYSTEM PRIVATE /usr/include/stb)
add_library(afterglow_lib STATIC ${LIB_SOURCES})
# generated/afterglow_commit.h: the commit a study's shards record (tools/cmake/commit.cmake).
add_custom_target(afterglow_commit COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
  -DOUT=${CMAKE_BINARY_DIR}/generated/afterglow_commit.h -P ${CMAKE_SOURCE_DIR}/tools/cmake/commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/afterglow_commit.h)
add_dependencies(afterglow_lib afterglow_commit)
target_include_directories(afterglow_lib PRIVATE ${CMAKE_BINARY_DIR}/generated)
# shaders/: C++ includes the structs it shares with the shaders from there (common/interop.hlsli).
target_include_directories(afterglow_lib PUBLIC src shaders)
target_include_directories(afterglow_lib SYSTEM PUBLIC /usr/include/stb)
target_compile_options(afterglow_lib PRIVATE ${WARNINGS})
target_compile_definitions(afterglow_lib PUBLIC
  GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL
  AFTERGLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(afterglow_lib PUBLIC Vulkan::Vulkan assimp::assimp OpenEXR::OpenEXR
  nlohmann_json::nlohmann_json spdlog::spdlog glm::glm embree imgui_backends minizip spirv-cross-c-shared ${SHADERC_LIBS})

add_executable(afterglow src/app/main.cpp $<TARGET_OBJECTS:imgui_stb>)
target_compile_options(afterglow PRIVATE ${WARNINGS})
target_link_libraries(afterglow PRIVATE afterglow_lib CLI11::CLI11)

enable_testing()
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
add_executable(afterglow_tests ${TEST_SOURCES} $<TARGET_OBJECTS:imgui_stb>)
# -Wno-subobject-linkage: in a unity batch a test file is not the "main file", so GCC warns that
# each TEST_F's class derives from a fixture in an anonymous namespace; within one file that is fine.
target_compile_options(afterglow_tests PRIVATE ${WARNINGS} -Wno-subobject-linkage)
target_compile_definitions(afterglow_tests PRIVATE
  AFTERGLOW_EXE="$<TARGET_FILE:afterglow>")
target_include_directories(afterglow_tests PRIVATE tests)
target_link_libraries(afterglow_tests PRIVATE afterglow_lib GTest::gtest GTest::gtest_main)
# Exported symbols: a hung test's stack (tests/support/watchdog.cpp) names the functions.
set_target_properties(afterglow_tests PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(afterglow_tests afterglow)
include(GoogleTest)
gtest_discover_tests(afterglow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

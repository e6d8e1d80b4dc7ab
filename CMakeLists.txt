cmake_minimum_required(VERSION 3.25)
project(Cutaway VERSION 0.1.0 LANGUAGES C CXX)

option(CUTAWAY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CUTAWAY_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(CUTAWAY_BUILD_RENDER "Build the OpenGL renderer (EGL headless)" ON)
option(CUTAWAY_BUILD_STUDIO "Build Cutaway Studio (GLFW + Dear ImGui)" ON)
option(CUTAWAY_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(CUTAWAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CUTAWAY_PCH "Precompile the common third-party headers (faster builds)" ON)
option(CUTAWAY_UNITY_TESTS "Compile the test sources in batches of 6 (half the compile time of a fresh build; turn OFF when editing tests one at a time)" ON)
option(CUTAWAY_BUILD_TOOLS "Build the example data generators (tools/)" ON)
option(CUTAWAY_WITH_POISSON "Build the Poisson reconstruction of pasted point clouds (CGAL; minutes of compile time under the sanitizers)" ON)
option(CUTAWAY_WITH_OPENVDB "Write .vdb volume files (needs libopenvdb-dev; without it .vdb export says so and the rest builds)" ON)
option(CUTAWAY_BUILD_STUDIO_WINDOW "Build Studio's window executable and its end-to-end test (the logic and its tests build without)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(CUTAWAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# CGAL 5 is header-only; its CMake config would also force its own build flags, so we only
# need the headers plus GMP/MPFR for exact predicates.
find_path(CGAL_INCLUDE_DIR CGAL/Constrained_Delaunay_triangulation_2.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATHS /usr/include/stb REQUIRED)
find_path(TINYOBJ_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
find_library(TINYOBJ_LIBRARY tinyobjloader_double REQUIRED)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_library(TINYGLTF_LIBRARY tinygltf REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_package(ZLIB REQUIRED)  # gzip-encoded NRRD volumes
set(CUTAWAY_VDB_SOURCE src/io/vdb_unavailable.cpp)
if(CUTAWAY_WITH_OPENVDB)
  # Debian's FindOpenVDB.cmake also asks for Boost.Iostreams' CMake files, which
  # libopenvdb-dev does not bring: the header and the library are all the writer needs.
  find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
  find_library(OPENVDB_LIBRARY openvdb)
  find_library(TBB_LIBRARY tbb)
  find_library(IMATH_LIBRARY Imath)  # OpenVDB's half floats
  if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY AND TBB_LIBRARY AND IMATH_LIBRARY)
    set(CUTAWAY_VDB_SOURCE src/io/vdb.cpp)
  else()
    message(STATUS "OpenVDB not found (libopenvdb-dev): .vdb export is left out of this build")
  endif()
endif()

# ---------------------------------------------------------------- core modules
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/cutaway/version.h @ONLY)

# Each module is its own static library that links only the modules below it, so a dependency
# that runs the wrong way fails to link (docs/architecture.md shows the layers).
set(CUTAWAY_MODULES)
function(cutaway_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(cutaway_${name} STATIC ${M_SOURCES})
  add_library(cutaway::${name} ALIAS cutaway_${name})
  target_include_directories(cutaway_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
  target_link_libraries(cutaway_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  target_compile_options(cutaway_${name} PRIVATE -Wall -Wextra -Wno-unused-parameter
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)  # GCC 12 reports false -Wrestrict positives inside std::string
  # CGAL's exact predicates rely on strict IEEE rounding; never let fast-math near them.
  target_compile_options(cutaway_${name} PRIVATE -fno-fast-math -frounding-math)
  # Every module has the same flags, so all share the first module's precompiled header.
  if(CUTAWAY_PCH)
    if(name STREQUAL "base")
      target_precompile_headers(cutaway_base PRIVATE ${CMAKE_SOURCE_DIR}/cmake/precompiled.h)
    else()
      target_precompile_headers(cutaway_${name} REUSE_FROM cutaway_base)
    endif()
  endif()
  set(CUTAWAY_MODULES ${CUTAWAY_MODULES} cutaway_${name} PARENT_SCOPE)
endfunction()

# Errors, progress, the thread pool and the digest: what every module uses.
cutaway_module(base SOURCES src/error.cpp src/parallel.cpp src/memory.cpp
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)  # the modules' precompiled header has it
cutaway_module(geometry
  SOURCES src/geometry/stroke.cpp src/geometry/camera.cpp src/geometry/mesh.cpp src/geometry/mesh_topology.cpp
          src/geometry/primitives.cpp src/geometry/triangulate.cpp src/geometry/closest_point.cpp src/geometry/plane.cpp
  PUBLIC cutaway::base
  PRIVATE ${MPFR_LIBRARY} ${GMP_LIBRARY})
target_include_directories(cutaway_geometry SYSTEM PRIVATE ${CGAL_INCLUDE_DIR})
cutaway_module(volume SOURCES src/volume/surface_extraction.cpp src/volume/distance_transform.cpp src/volume/dense_field.cpp src/volume/mesh_to_volume.cpp
  PUBLIC cutaway::geometry)
cutaway_module(io
  SOURCES src/io/atomic_file.cpp src/io/mesh_io.cpp src/io/obj.cpp src/io/ply.cpp src/io/stl.cpp src/io/gltf.cpp
          src/io/image.cpp src/io/volume_file.cpp src/io/json_file.cpp src/io/nrrd.cpp ${CUTAWAY_VDB_SOURCE}
  PUBLIC cutaway::volume cutaway::geometry nlohmann_json::nlohmann_json
  PRIVATE ${TINYOBJ_LIBRARY} ${TINYGLTF_LIBRARY} ${STB_LIBRARY} ZLIB::ZLIB)
if(CUTAWAY_VDB_SOURCE STREQUAL "src/io/vdb.cpp")
  target_include_directories(cutaway_io SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(cutaway_io PRIVATE ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
  set_source_files_properties(src/io/vdb.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
target_include_directories(cutaway_io SYSTEM PRIVATE ${STB_INCLUDE_DIR} ${TINYOBJ_INCLUDE_DIR} ${TINYGLTF_INCLUDE_DIR})
cutaway_module(model
  SOURCES src/model/model.cpp src/model/derived.cpp src/model/params.cpp src/model/document.cpp src/model/history.cpp
          src/model/operation.cpp src/model/region_operations.cpp src/model/model_export.cpp src/model/volume_export.cpp src/model/particles.cpp
  PUBLIC cutaway::io cutaway::volume cutaway::geometry nlohmann_json::nlohmann_json)
cutaway_module(sketch
  SOURCES src/sketch/inflate.cpp src/sketch/sketch_volume.cpp src/sketch/sketch_operations.cpp src/sketch/extrude.cpp
  PUBLIC cutaway::model)
cutaway_module(cut
  SOURCES src/cut/plane_cut.cpp src/cut/cap_texture.cpp src/cut/cut_scene.cpp src/cut/model_cut.cpp
          src/cut/cut_settings.cpp src/cut/cut_operations.cpp
  PUBLIC cutaway::model)
cutaway_module(section
  SOURCES src/section/section_plane.cpp src/section/plane_raster.cpp src/section/division.cpp src/section/partition.cpp
          src/section/section_operations.cpp src/section/section_query.cpp src/section/distance_cache.cpp src/section/label_import.cpp
  PUBLIC cutaway::sketch cutaway::model)
cutaway_module(paint
  SOURCES src/paint/guide_field.cpp src/paint/particle_synthesis.cpp src/paint/solid_texture.cpp src/paint/region_paint.cpp
          src/paint/paint_operations.cpp
  PUBLIC cutaway::section cutaway::model)
# The ARAP solver needs only geometry; the Model deformation (model_deform.cpp) re-synthesizes
# painted particles, so the module sits above paint.
cutaway_module(deform SOURCES src/deform/arap_2d.cpp src/deform/barycentric.cpp src/deform/tessellate.cpp src/deform/model_deform.cpp
  PUBLIC cutaway::paint cutaway::section cutaway::model)
# Copy-paste along stroke handles (the copy-paste paper): the ARAP solver and the mesh files.
if(CUTAWAY_WITH_POISSON)
  set(CUTAWAY_POISSON_SOURCE src/repeat/reconstruct.cpp)
else()
  set(CUTAWAY_POISSON_SOURCE src/repeat/reconstruct_unavailable.cpp)  # throws Error(Unsupported)
endif()
cutaway_module(repeat SOURCES src/repeat/depth_image.cpp src/repeat/repetition.cpp src/repeat/source.cpp src/repeat/paste.cpp
          src/repeat/handle_strokes.cpp src/repeat/repeat_operations.cpp src/repeat/straighten.cpp ${CUTAWAY_POISSON_SOURCE}
  PUBLIC cutaway::deform cutaway::model cutaway::io cutaway::geometry)
target_include_directories(cutaway_repeat SYSTEM PRIVATE ${CGAL_INCLUDE_DIR})  # Poisson reconstruction
if(CUTAWAY_SANITIZE AND CUTAWAY_WITH_POISSON)
  # UBSan flags a null reference inside CGAL's Poisson code (Poisson_reconstruction_function.h,
  # Cell_hint::get, harmless): that file keeps AddressSanitizer only (and its own flags, so no
  # shared precompiled header).
  set_source_files_properties(src/repeat/reconstruct.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=undefined" SKIP_PRECOMPILE_HEADERS ON)
endif()
# The one file above all modules: composes their Document operations.
cutaway_module(operations SOURCES src/operations.cpp
  PUBLIC cutaway::repeat cutaway::deform cutaway::paint cutaway::section cutaway::sketch cutaway::cut cutaway::model)

# The umbrella: every module of the core (no OpenGL).
add_library(cutaway_core INTERFACE)
add_library(cutaway::core ALIAS cutaway_core)
target_link_libraries(cutaway_core INTERFACE cutaway::operations cutaway::repeat cutaway::deform cutaway::paint cutaway::section cutaway::sketch cutaway::cut cutaway::model
  cutaway::io cutaway::volume cutaway::geometry cutaway::base)

# ---------------------------------------------------------------- renderer (OpenGL, EGL)
if(CUTAWAY_BUILD_RENDER)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
  add_library(cutaway_render
    src/render/renderer.cpp
    src/render/headless_context.cpp
  )
  add_library(cutaway::render ALIAS cutaway_render)
  target_link_libraries(cutaway_render PUBLIC cutaway::model PRIVATE PkgConfig::EPOXY)
  target_compile_options(cutaway_render PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# ---------------------------------------------------------------- the cutaway command
if(CUTAWAY_BUILD_RENDER)
  add_executable(cutaway apps/cli/main.cpp apps/cli/commands.cpp apps/cli/cut_command.cpp apps/cli/repeat_command.cpp)
  target_link_libraries(cutaway PRIVATE cutaway::core cutaway::render CLI11::CLI11)
  target_compile_options(cutaway PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# ---------------------------------------------------------------- Cutaway Studio
if(CUTAWAY_BUILD_STUDIO AND CUTAWAY_BUILD_RENDER)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  # Debian's libimgui-dev: a static library with the GLFW and OpenGL 3 backends compiled in.
  find_path(IMGUI_INCLUDE_DIR imgui.h PATHS /usr/include/imgui REQUIRED)
  find_path(IMGUI_BACKENDS_DIR imgui_impl_glfw.h PATHS /usr/include/imgui/backends REQUIRED)
  find_library(IMGUI_LIBRARY imgui REQUIRED)
  add_library(imgui_system INTERFACE)
  target_include_directories(imgui_system SYSTEM INTERFACE ${IMGUI_INCLUDE_DIR} ${IMGUI_BACKENDS_DIR})
  target_link_libraries(imgui_system INTERFACE ${IMGUI_LIBRARY} ${STB_LIBRARY} ${CMAKE_DL_LIBS})
  # The application logic (no window): tools, files, history, view; tested without a display.
  # Every tools/*.cpp is a tool (see tool.h): a new file is picked up at the next build.
  file(GLOB CUTAWAY_STUDIO_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/studio/tools/*.cpp)
  add_library(cutaway_studio_lib STATIC
    apps/studio/studio_app.cpp
    apps/studio/view_navigation.cpp
    apps/studio/command.cpp
    apps/studio/tool.cpp
    ${CUTAWAY_STUDIO_TOOL_SOURCES}
    apps/studio/file_dialog.cpp
    apps/studio/native_chooser.cpp
    apps/studio/input_queue.cpp
    apps/studio/control_panel.cpp
    apps/studio/ui.cpp
  )
  target_include_directories(cutaway_studio_lib PUBLIC apps/studio)
  target_link_libraries(cutaway_studio_lib PUBLIC cutaway::core imgui_system PkgConfig::GLFW)
  target_compile_options(cutaway_studio_lib PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(CUTAWAY_PCH)
    target_precompile_headers(cutaway_studio_lib PRIVATE ${CMAKE_SOURCE_DIR}/cmake/precompiled.h)
  endif()
  if(CUTAWAY_BUILD_STUDIO_WINDOW)
    add_executable(cutaway-studio apps/studio/main.cpp)
    target_link_libraries(cutaway-studio PRIVATE cutaway_studio_lib cutaway::render PkgConfig::EPOXY CLI11::CLI11)
    target_compile_options(cutaway-studio PRIVATE -Wall -Wextra -Wno-unused-parameter)
  endif()
endif()

# ---------------------------------------------------------------- tests
if(CUTAWAY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(CUTAWAY_TEST_SOURCES
    tests/parallel_test.cpp
    tests/geometry/stroke_test.cpp
    tests/geometry/camera_test.cpp
    tests/geometry/mesh_test.cpp
    tests/geometry/mesh_topology_test.cpp
    tests/geometry/primitives_test.cpp
    tests/geometry/triangulate_test.cpp
    tests/geometry/planar_test.cpp
    tests/geometry/bilinear_test.cpp
    tests/geometry/closest_point_test.cpp
    tests/volume/grid_test.cpp
    tests/volume/surface_extraction_test.cpp
    tests/volume/brick_update_test.cpp
    tests/volume/distance_transform_test.cpp
    tests/volume/mesh_to_volume_test.cpp
    tests/io/mesh_io_test.cpp
    tests/io/image_test.cpp
    tests/io/volume_file_test.cpp
    tests/io/nrrd_test.cpp
    tests/sketch/inflate_test.cpp
    tests/sketch/sketch_operations_test.cpp
    tests/sketch/extrude_test.cpp
    tests/cut/plane_cut_test.cpp
    tests/cut/cap_texture_test.cpp
    tests/cut/cut_scene_test.cpp
    tests/cut/model_cut_test.cpp
    tests/cut/cut_operations_test.cpp
    tests/cut/cut_settings_test.cpp
    tests/cut/plane_steps_test.cpp
    tests/cut/cut_caps_test.cpp
    tests/section/distance_cache_test.cpp
    tests/section/division_test.cpp
    tests/section/section_cut_test.cpp
    tests/section/label_import_test.cpp
    tests/paint/particle_synthesis_test.cpp
    tests/paint/paint_operations_test.cpp
    tests/deform/arap_2d_test.cpp
    tests/deform/model_deform_test.cpp
    tests/repeat/repetition_test.cpp
    tests/repeat/paste_test.cpp
    tests/repeat/repeat_operations_test.cpp
    tests/repeat/straighten_test.cpp
    tests/repeat/reconstruct_test.cpp
    tests/examples_replay_test.cpp
  )
  # One GoogleTest environment registers the built-in operations for every suite that replays.
  add_library(cutaway_test_environment OBJECT tests/fixtures/builtin_operations_environment.cpp)
  target_link_libraries(cutaway_test_environment PUBLIC cutaway::core GTest::gtest)
  # Every test executable has the same floating-point flags (CGAL's predicates need strict
  # rounding in the triangulation tests), so all share one precompiled header.
  function(cutaway_test_flags target)
    target_compile_options(${target} PRIVATE -fno-fast-math -frounding-math)
    if(CUTAWAY_UNITY_TESTS AND NOT target STREQUAL "cutaway_test_environment")
      # One translation unit per 6 test files: Eigen's, GoogleTest's and our headers' templates
      # are instantiated and compiled once per batch instead of once per file.
      set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
    endif()
    if(CUTAWAY_PCH)
      if(target STREQUAL "cutaway_test_environment")
        target_precompile_headers(${target} PRIVATE ${CMAKE_SOURCE_DIR}/cmake/precompiled_test.h)
      else()
        target_precompile_headers(${target} REUSE_FROM cutaway_test_environment)
      endif()
    endif()
  endfunction()
  cutaway_test_flags(cutaway_test_environment)
  add_executable(cutaway-tests ${CUTAWAY_TEST_SOURCES})
  target_compile_definitions(cutaway-tests PRIVATE CUTAWAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(cutaway-tests PRIVATE tests)
  target_link_libraries(cutaway-tests PRIVATE cutaway_test_environment cutaway::core GTest::gtest GTest::gtest_main ${MPFR_LIBRARY} ${GMP_LIBRARY} ZLIB::ZLIB)
  # The triangulation tests compare against CGAL's own constrained Delaunay triangulation.
  target_include_directories(cutaway-tests SYSTEM PRIVATE ${CGAL_INCLUDE_DIR})
  cutaway_test_flags(cutaway-tests)
  gtest_discover_tests(cutaway-tests DISCOVERY_TIMEOUT 60)
  # Replay fuzzing with a seeded engine (fuzz/document_generator.h): label `fuzz`, which the
  # README's test command does not run (ctest --preset replay-fuzz runs it).
  add_executable(cutaway-replay-fuzz tests/fuzz/replay_fuzz_main.cpp)
  target_include_directories(cutaway-replay-fuzz PRIVATE fuzz)
  target_link_libraries(cutaway-replay-fuzz PRIVATE cutaway::core)
  add_test(NAME replay_fuzz COMMAND cutaway-replay-fuzz 300 1 8 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(replay_fuzz PROPERTIES LABELS fuzz TIMEOUT 3600)
  # The model layer alone: links cutaway::model and below, no sketch or cut object, and replays
  # documents of region operations (proof that model knows none of the modules above it).
  add_executable(cutaway-model-tests tests/model/document_test.cpp tests/model/history_test.cpp
                                     tests/model/region_operations_test.cpp tests/model/model_layer_test.cpp
                                     tests/model/derived_test.cpp tests/model/model_export_test.cpp
                                     tests/model/region_operations_environment.cpp)
  target_include_directories(cutaway-model-tests PRIVATE tests)
  target_link_libraries(cutaway-model-tests PRIVATE cutaway::model GTest::gtest GTest::gtest_main)
  cutaway_test_flags(cutaway-model-tests)
  gtest_discover_tests(cutaway-model-tests DISCOVERY_TIMEOUT 60)
  # Allocation counting replaces operator new, which the sanitizers own: not in that build.
  if(NOT CUTAWAY_SANITIZE)
    add_executable(cutaway-alloc-tests tests/cut/cut_allocation_test.cpp)
    target_include_directories(cutaway-alloc-tests PRIVATE tests)
    target_link_libraries(cutaway-alloc-tests PRIVATE cutaway_test_environment cutaway::core GTest::gtest GTest::gtest_main)
    cutaway_test_flags(cutaway-alloc-tests)
    gtest_discover_tests(cutaway-alloc-tests DISCOVERY_TIMEOUT 60)
  endif()
  if(CUTAWAY_BUILD_RENDER)
    # Renderer and CLI tests load Mesa's drivers, which keep allocations until exit; leak
    # checking stays on for the core tests above.
    add_executable(cutaway-render-tests tests/render/renderer_test.cpp tests/cli/cli_test.cpp)
    target_include_directories(cutaway-render-tests PRIVATE tests)
    target_link_libraries(cutaway-render-tests PRIVATE cutaway_test_environment cutaway::core cutaway::render GTest::gtest GTest::gtest_main)
    target_compile_definitions(cutaway-render-tests PRIVATE CUTAWAY_CLI_PATH="$<TARGET_FILE:cutaway>")
    add_dependencies(cutaway-render-tests cutaway)
    cutaway_test_flags(cutaway-render-tests)
    gtest_discover_tests(cutaway-render-tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  if(TARGET cutaway_studio_lib)
    add_executable(cutaway-studio-tests tests/studio/studio_app_test.cpp tests/studio/view_navigation_test.cpp
                                        tests/studio/sketch_tool_test.cpp tests/studio/cut_explorer_tool_test.cpp tests/studio/section_tool_test.cpp tests/studio/paint_tool_test.cpp
                                        tests/studio/deform_tool_test.cpp tests/studio/copy_paste_tool_test.cpp tests/studio/tool_interface_test.cpp
                                        tests/studio/input_queue_test.cpp tests/studio/native_chooser_test.cpp)
    target_include_directories(cutaway-studio-tests PRIVATE tests)
    target_link_libraries(cutaway-studio-tests PRIVATE cutaway_test_environment cutaway_studio_lib GTest::gtest GTest::gtest_main)
    cutaway_test_flags(cutaway-studio-tests)
    gtest_discover_tests(cutaway-studio-tests DISCOVERY_TIMEOUT 60)
  endif()
  if(TARGET cutaway-studio)
    # End to end in a real window: Xvfb + Mesa's software renderer, driven by xdotool.
    add_executable(cutaway-studio-e2e-tests tests/studio/studio_e2e_test.cpp)
    target_include_directories(cutaway-studio-e2e-tests PRIVATE tests)
    target_link_libraries(cutaway-studio-e2e-tests PRIVATE cutaway_test_environment cutaway::core GTest::gtest GTest::gtest_main)
    target_compile_definitions(cutaway-studio-e2e-tests PRIVATE CUTAWAY_STUDIO_PATH="$<TARGET_FILE:cutaway-studio>"
                               CUTAWAY_CLI_PATH="$<TARGET_FILE:cutaway>")
    add_dependencies(cutaway-studio-e2e-tests cutaway-studio cutaway)
    cutaway_test_flags(cutaway-studio-e2e-tests)
    find_program(XVFB_RUN xvfb-run)
    if(XVFB_RUN)
      add_test(NAME studio_end_to_end
               COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:cutaway-studio-e2e-tests>)
      set(CUTAWAY_E2E_ENV "ASAN_OPTIONS=detect_leaks=0")
      if(CUTAWAY_SANITIZE)
        list(APPEND CUTAWAY_E2E_ENV "CUTAWAY_E2E_RESOLUTION=96")
      endif()
      # Serial: timing-driven input must not compete with other tests for the 2 cores.
      # Label "window": the debug (ASan) test preset skips it (2+ minutes serial under the
      # sanitizers; the Studio logic is covered there by cutaway-studio-tests).
      set_tests_properties(studio_end_to_end PROPERTIES TIMEOUT 900 ENVIRONMENT "${CUTAWAY_E2E_ENV}" RUN_SERIAL TRUE LABELS window)
    else()
      message(WARNING "xvfb-run not found (apt-get install xvfb xauth xdotool x11-apps): the Studio end-to-end test is not registered")
    endif()
  endif()
endif()

# ---------------------------------------------------------------- real clients
# Blender, OpenVDB's Python module and NumPy open what `cutaway run --export` writes (label
# "clients": `ctest --preset clients`; the default runs skip it). Each is skipped with a message
# where its client is not installed.
if(CUTAWAY_BUILD_TESTS)
  foreach(client blender openvdb numpy)
    add_test(NAME clients.${client}
             COMMAND ${CMAKE_SOURCE_DIR}/tests/clients/run_client.sh ${client} $<TARGET_FILE:cutaway> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/clients/${client})
    set_tests_properties(clients.${client} PROPERTIES LABELS clients SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()

# ---------------------------------------------------------------- benchmarks
if(CUTAWAY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(cutaway-bench bench/geometry_bench.cpp bench/volume_bench.cpp bench/model_bench.cpp bench/cut_bench.cpp bench/model_cut_bench.cpp bench/sketch_bench.cpp bench/section_bench.cpp bench/paint_bench.cpp bench/deform_bench.cpp bench/repeat_bench.cpp bench/bench_main.cpp)
  target_include_directories(cutaway-bench PRIVATE tests)
  target_compile_definitions(cutaway-bench PRIVATE CUTAWAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(cutaway-bench PRIVATE cutaway::core benchmark::benchmark)
  if(CUTAWAY_PCH)
    target_precompile_headers(cutaway-bench PRIVATE ${CMAKE_SOURCE_DIR}/cmake/precompiled.h)
  endif()
  if(CUTAWAY_BUILD_RENDER)
    target_sources(cutaway-bench PRIVATE bench/render_bench.cpp)
    target_link_libraries(cutaway-bench PRIVATE cutaway::render PkgConfig::EPOXY)
  endif()
  # Optional reference for the plane-cut benchmark (apt-get install libvtk9-dev); never needed
  # to build or test Cutaway.
  find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel FiltersGeneral)
  if(VTK_FOUND)
    target_sources(cutaway-bench PRIVATE bench/vtk_bench.cpp)
    target_link_libraries(cutaway-bench PRIVATE ${VTK_LIBRARIES})
    message(STATUS "cutaway-bench: comparing plane cuts against VTK ${VTK_VERSION}")
  endif()
endif()

# ---------------------------------------------------------------- fuzzing (clang libFuzzer)
if(CUTAWAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CUTAWAY_FUZZ needs clang (use the 'fuzz' preset)")
  endif()
  foreach(module ${CUTAWAY_MODULES})
    target_compile_options(${module} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endforeach()
  set(CUTAWAY_FUZZ_NAMES obj ply stl gltf document nrrd)
  foreach(index RANGE 5)
    list(GET CUTAWAY_FUZZ_NAMES ${index} name)
    add_executable(fuzz-${name} fuzz/fuzz_loaders.cpp)
    target_compile_definitions(fuzz-${name} PRIVATE CUTAWAY_FUZZ_TARGET=${index})
    target_compile_options(fuzz-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz-${name} PRIVATE cutaway::core)
  endforeach()
  add_executable(fuzz-replay fuzz/fuzz_replay.cpp)
  target_compile_options(fuzz-replay PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz-replay PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz-replay PRIVATE cutaway::core)
  add_executable(fuzz-triangulate fuzz/fuzz_triangulate.cpp)
  target_compile_options(fuzz-triangulate PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz-triangulate PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz-triangulate PRIVATE cutaway::core)
endif()

# ---------------------------------------------------------------- example data generator
if(CUTAWAY_BUILD_TOOLS)
  # Built on request (cmake --build --preset release --target cutaway-make-owada-examples): the
  # examples they write are committed, and the default build and the tests do not need them.
  add_executable(cutaway-make-organ-example EXCLUDE_FROM_ALL tools/make_organ_example.cpp)
  target_include_directories(cutaway-make-organ-example PRIVATE tests)
  target_link_libraries(cutaway-make-organ-example PRIVATE cutaway::core)
  add_executable(cutaway-make-owada-examples EXCLUDE_FROM_ALL tools/make_owada_examples.cpp)
  target_link_libraries(cutaway-make-owada-examples PRIVATE cutaway::core)
endif()

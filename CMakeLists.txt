cmake_minimum_required(VERSION 3.18)
project(forearm VERSION 0.1.0 LANGUAGES C CXX)

# One build for the whole system. Each src/ folder is one library; apps/ holds one small main
# per executable. Sources are globbed per folder so that adding a file needs no CMake edit.

option(FOREARM_GUI "Build the viz with a GLFW window backend (OSMesa is always built)" ON)
option(FOREARM_BENCH "Build the benchmarks in bench/" OFF)
option(FOREARM_TESTS "Build the tests in test/" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# ccache when present: a second build of the same sources (another clone, a worktree) compiles
# only what changed. FOREARM_CCACHE=OFF builds without it.
option(FOREARM_CCACHE "Compile through ccache when it is installed" ON)
find_program(CCACHE_PROGRAM ccache)
if(FOREARM_CCACHE AND CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(EXPAT REQUIRED IMPORTED_TARGET expat)  # the stream header XML of XDF files
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)  # rig files (src/lab/rig.*)
if(FOREARM_GUI)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
endif()
find_program(LCM_GEN lcm-gen REQUIRED)
# liblsl comes in PyPI's pylsl wheel, installed by scripts/setup.sh into the project venv
# (FOREARM_VENV, default .venv); the build tree's RPATH points at it.
set(FOREARM_VENV "${CMAKE_SOURCE_DIR}/.venv" CACHE PATH "venv that holds pylsl (liblsl) and pyxdf")
file(GLOB LSL_LIBRARY_CANDIDATES "${FOREARM_VENV}/lib/python3*/site-packages/pylsl/lib/liblsl.so.2")
if(NOT LSL_LIBRARY_CANDIDATES)
  message(FATAL_ERROR "liblsl not found in ${FOREARM_VENV}: run 'make setup' (scripts/setup.sh installs pylsl there), or set -DFOREARM_VENV=DIR")
endif()
list(GET LSL_LIBRARY_CANDIDATES 0 LSL_LIBRARY)
add_library(forearm_liblsl SHARED IMPORTED)
set_target_properties(forearm_liblsl PROPERTIES IMPORTED_LOCATION "${LSL_LIBRARY}" IMPORTED_NO_SONAME FALSE)
set(FOREARM_PYTHON_VENV "${FOREARM_VENV}/bin/python")

# --- message types: C++ and Python generated at build time -----------------------------------
file(GLOB LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lcmtypes/*.lcm)
set(LCM_GEN_DIR ${CMAKE_BINARY_DIR}/generated)
set(LCM_HEADERS)
set(LCM_PYTHON)
foreach(type ${LCM_TYPES})
  get_filename_component(name ${type} NAME_WE)
  list(APPEND LCM_HEADERS ${LCM_GEN_DIR}/cpp/forearm/${name}.hpp)
  list(APPEND LCM_PYTHON ${LCM_GEN_DIR}/python/forearm/${name}.py)
endforeach()
add_custom_command(
  OUTPUT ${LCM_HEADERS} ${LCM_PYTHON}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_GEN_DIR}/cpp ${LCM_GEN_DIR}/python
  COMMAND ${LCM_GEN} -x --cpp-hpath ${LCM_GEN_DIR}/cpp ${LCM_TYPES}
  COMMAND ${LCM_GEN} -p --ppath ${LCM_GEN_DIR}/python ${LCM_TYPES}
  DEPENDS ${LCM_TYPES}
  COMMENT "lcm-gen: forearm message types")
add_custom_target(forearm_lcmtypes_gen DEPENDS ${LCM_HEADERS} ${LCM_PYTHON})
add_library(forearm_lcmtypes INTERFACE)
add_dependencies(forearm_lcmtypes forearm_lcmtypes_gen)
target_include_directories(forearm_lcmtypes INTERFACE ${LCM_GEN_DIR}/cpp)
target_link_libraries(forearm_lcmtypes INTERFACE PkgConfig::LCM)

# --- libraries ----------------------------------------------------------------------------------
# One library per src/ folder, target forearm_<folder>. DEPENDS names the folders it may use
# (their includes and their link): a folder must be declared before any folder that depends on it,
# so the graph has no cycles, and the `layering` test (cmake/check_layering.cmake) fails when a
# file includes from a folder its library did not declare. PURE libraries are the algorithms:
# they may not include LCM, GL, device or LSL headers (DESIGN: algorithms never touch the bus).
set(FOREARM_LAYERS "")
# PURE libraries live in src/core/<dir>, the others in src/<dir>; both roots are on the include
# path, so an include names the library's folder either way ("orientation/…", "bus/…").
function(forearm_library dir)
  cmake_parse_arguments(arg "PURE" "" "DEPENDS;LINK" ${ARGN})
  set(name forearm_${dir})
  set(kind "nodes")
  set(root ${CMAKE_SOURCE_DIR}/src)
  if(arg_PURE)
    set(kind "pure")
    set(root ${CMAKE_SOURCE_DIR}/src/core)
  endif()
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${root}/${dir}/*.cpp)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/src/core)
  foreach(dep ${arg_DEPENDS})
    if(NOT TARGET forearm_${dep})
      message(FATAL_ERROR "forearm_library(${dir}): DEPENDS ${dep} is not a library declared before it")
    endif()
    target_link_libraries(${name} PUBLIC forearm_${dep})
  endforeach()
  target_link_libraries(${name} PUBLIC ${arg_LINK})
  string(REPLACE ";" "," deps "${arg_DEPENDS}")
  set(FOREARM_LAYERS "${FOREARM_LAYERS}${dir} ${kind} ${deps}\n" PARENT_SCOPE)
endfunction()

# The algorithms, by domain (each folder's README names its equations and its front door).
forearm_library(common PURE LINK Eigen3::Eigen nlohmann_json::nlohmann_json)
forearm_library(records PURE DEPENDS common)
forearm_library(orientation PURE DEPENDS common)
forearm_library(simulation PURE DEPENDS common)
forearm_library(calibration PURE DEPENDS common orientation LINK Ceres::ceres)
forearm_library(noise PURE DEPENDS common records orientation calibration)
forearm_library(streams PURE DEPENDS common records LINK PkgConfig::EXPAT)
forearm_library(tac PURE DEPENDS common orientation)
forearm_library(questionnaire PURE DEPENDS common)
forearm_library(participant_model PURE DEPENDS common orientation tac)
# The JSON files of data/<dir> compiled into a library as strings (cmake/embed_json.cmake), so
# every executable finds them by name wherever it runs.
function(forearm_embed_json target dir out header namespace element function)
  cmake_parse_arguments(E "" "EXCLUDE" "" ${ARGN})
  file(GLOB files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/${dir}/*.json)
  set(cpp ${CMAKE_BINARY_DIR}/generated/${out})
  add_custom_command(OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -DOUT=${cpp} -DIN_DIR=${CMAKE_SOURCE_DIR}/data/${dir}
            -DHEADER=${header} -DNAMESPACE=${namespace} -DELEMENT=${element}
            -DFUNCTION=${function} -DEXCLUDE=${E_EXCLUDE}
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_json.cmake
    DEPENDS ${files} ${CMAKE_SOURCE_DIR}/cmake/embed_json.cmake
    COMMENT "embedding data/${dir}"
    VERBATIM)
  target_sources(${target} PRIVATE ${cpp})
endfunction()

# The device profiles, for --device-profile NAME.
forearm_embed_json(forearm_streams devices device_profiles.cpp streams/device_profiles.hpp
                   forearm::detail "std::pair<std::string, std::string>" builtin_device_profiles)
# The questionnaire instruments by name (not the *_counts.json reference counts).
forearm_embed_json(forearm_questionnaire questionnaires questionnaire_presets.cpp
                   questionnaire/questionnaire_presets.hpp forearm::detail
                   "std::pair<std::string, std::string>" builtin_questionnaires
                   EXCLUDE "_counts\\.json$")

# The Lab Streaming Layer: liblsl behind a small C++ face (no bus, no forearm types).
forearm_library(lsl LINK forearm_liblsl)

# LCM glue shared by the nodes: channels, clocks, message conversion.
forearm_library(bus DEPENDS common records LINK forearm_lcmtypes fmt::fmt)

# forearm's own signals on LSL (forearm-lsl-out): the mapping, and the node that pushes them.
forearm_library(lsl_out DEPENDS bus lsl)

forearm_library(acquisition DEPENDS common records orientation simulation noise calibration streams bus lsl LINK PkgConfig::HIDAPI)

forearm_library(tracker DEPENDS common records orientation calibration streams bus)

# The offline tools and the device stand-ins (forearm-allan, forearm-calibrate,
# forearm-lsl-device): each run as one function, and its options (*_cli.*).
forearm_library(tools DEPENDS common records noise calibration streams bus lsl acquisition)

forearm_library(viz DEPENDS common bus questionnaire LINK PkgConfig::OSMESA ${CMAKE_DL_LIBS})
target_include_directories(forearm_viz PUBLIC /usr/include/stb)
# The operator panel. Debian's libimgui is a static archive that also holds backends; only the
# core is used (the panel draws through our GL table, see src/viz/panel/imgui_renderer.hpp).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(forearm_viz PUBLIC PkgConfig::IMGUI)
if(FOREARM_GUI)
  # libX11: the pointer grab that confines the participant's pointer (src/viz/gl/glfw_surface.hpp).
  find_package(X11 REQUIRED)
  target_link_libraries(forearm_viz PUBLIC PkgConfig::GLFW X11::X11)
  target_compile_definitions(forearm_viz PUBLIC FOREARM_HAVE_GLFW=1)
endif()

# The TAC task runner's bus glue (the runner itself is in core/tac/).
forearm_library(task DEPENDS tac bus)

# The simulated participant's bus glue (the model itself is in core/participant_model/).
forearm_library(participant DEPENDS common orientation tac participant_model bus acquisition)

forearm_library(lab DEPENDS common orientation calibration bus lsl_out tac questionnaire LINK nlohmann_json::nlohmann_json
                PkgConfig::TOMLPLUSPLUS)
# The study protocols, forearm-lab's presets.
forearm_embed_json(forearm_lab protocols protocol_presets.cpp lab/protocol_presets.hpp
                   forearm::lab::detail ProtocolPresetText protocol_presets)
# The source version each session's manifest names (make reconfigures on every build).
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE FOREARM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FOREARM_GIT_DESCRIBE)
  set(FOREARM_GIT_DESCRIBE "unknown")
endif()
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/lab/lab_session.cpp PROPERTIES
                            COMPILE_DEFINITIONS "FOREARM_GIT_DESCRIBE=\"${FOREARM_GIT_DESCRIBE}\"")

# The declared graph, for the layering test.
file(WRITE ${CMAKE_BINARY_DIR}/layers.txt "${FOREARM_LAYERS}")

# --- executables --------------------------------------------------------------------------------
function(forearm_app name)
  add_executable(${name} ${CMAKE_SOURCE_DIR}/apps/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} CLI11::CLI11 Threads::Threads)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
forearm_app(forearm-acquire forearm_acquisition)
forearm_app(forearm-track forearm_tracker forearm_calibration)
forearm_app(forearm-viz forearm_viz)
forearm_app(forearm-lab forearm_lab)
forearm_app(forearm-task forearm_task)
forearm_app(forearm-participant forearm_participant forearm_tracker)
forearm_app(forearm-allan forearm_tools)
forearm_app(forearm-record forearm_lab)
forearm_app(forearm-calibrate forearm_tools)
forearm_app(forearm-lsl-out forearm_lsl_out)
forearm_app(forearm-lsl-device forearm_tools)
# forearm-report is Python (matplotlib): copied next to the other executables.
configure_file(${CMAKE_SOURCE_DIR}/scripts/forearm_report.py ${CMAKE_BINARY_DIR}/bin/forearm-report COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# Its questionnaire instruments and the thesis' answer counts, where bin/forearm-report looks.
file(GLOB questionnaire_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/questionnaires/*.json)
foreach(f ${questionnaire_files})
  get_filename_component(fname ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/share/forearm/questionnaires/${fname} COPYONLY)
endforeach()

if(FOREARM_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(FOREARM_BENCH)
  add_subdirectory(bench)
endif()

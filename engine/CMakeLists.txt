# The DEM engine, one static library per layer (docs/architecture.md). Each
# layer links only the layers below it; tests/check_layers.cmake (CTest
# `layers`) fails on any include that runs upward. The engine links
# neither NLopt nor SQLite: checked at configure time below.
function(soilunit_layer name)
  cmake_parse_arguments(LAYER "" "" "SOURCES;BELOW" ${ARGN})
  add_library(soilunit_${name} STATIC ${LAYER_SOURCES})
  target_include_directories(soilunit_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(soilunit_${name} PUBLIC ${LAYER_BELOW})
endfunction()

# Ground types: particles, species and pair coefficients, the cell, walls, bonds.
soilunit_layer(core
  SOURCES core/materials.cpp core/coefficients.cpp core/particles.cpp core/domain.cpp core/walls.cpp core/memory_budget.cpp
  BELOW Eigen3::Eigen OpenMP::OpenMP_CXX soilunit_version)
# Contact laws as stateless kernels, and the report's closed-form relations.
soilunit_layer(contact SOURCES contact/relations.cpp contact/dialect_conversion.cpp contact/submodels/registry.cpp
  BELOW soilunit_core)
# The compiled model (immutable) and the state (mutable).
soilunit_layer(model SOURCES model/state.cpp model/compile.cpp BELOW soilunit_contact)
# The stages: neighbor search, forces, integration; measurements over the state.
soilunit_layer(neighbor SOURCES neighbor/neighbor_list.cpp neighbor/contact_history.cpp neighbor/level_grids.cpp
  BELOW soilunit_model)
soilunit_layer(forces SOURCES forces/forces.cpp forces/bond_forces.cpp BELOW soilunit_model)
soilunit_layer(integrate SOURCES integrate/integration.cpp BELOW soilunit_model)
soilunit_layer(measure SOURCES measure/measure.cpp BELOW soilunit_model)
# Random sequential insertion of spheres (scene generators, the lab's gases).
soilunit_layer(packing SOURCES packing/random_insertion.cpp BELOW soilunit_core)
# The stepper that composes the stages.
soilunit_layer(step SOURCES step/simulation.cpp BELOW soilunit_neighbor soilunit_forces soilunit_integrate)
# Scene files, output writers, programmatic scenes.
soilunit_layer(io
  SOURCES io/json_reader.cpp io/dialect_reader.cpp io/particle_generators.cpp io/scene_config.cpp io/output.cpp io/staged_dir.cpp
  BELOW soilunit_step soilunit_measure soilunit_packing nlohmann_json::nlohmann_json)
soilunit_layer(scenes SOURCES scenes/bed_scene.cpp BELOW soilunit_step soilunit_measure)
# Laboratory tests.
soilunit_layer(lab
  SOURCES lab/specimen.cpp lab/cell_servo.cpp lab/periodic_tests.cpp lab/macro_properties.cpp lab/lab_config.cpp
          lab/lab_program.cpp lab/regular_packings.cpp lab/study.cpp lab/deposition.cpp lab/direct_shear.cpp
          lab/membrane.cpp lab/membrane_chamber.cpp lab/membrane_triaxial.cpp
  BELOW soilunit_io soilunit_measure soilunit_step)
# Decks for other DEM engines, running them, reading their results back.
soilunit_layer(decks
  SOURCES decks/engine_deck.cpp decks/periodic_triaxial_input.cpp decks/lammps_deck.cpp decks/liggghts_deck.cpp
          decks/keyword_fields.cpp decks/lsdyna_deck.cpp decks/lsdyna_triaxial_deck.cpp decks/engine_curve.cpp decks/engine_process.cpp decks/engine_triaxial.cpp
  BELOW soilunit_lab)

# Megascopic bodies: regions of soil units tiled into a container, settled
# under gravity, and their geostatic stresses (report Sec. 4.3).
soilunit_layer(assembly
  SOURCES assembly/container.cpp assembly/region_fill.cpp assembly/body.cpp assembly/geostatic.cpp
          assembly/lammps_body_deck.cpp
  BELOW soilunit_lab soilunit_decks)

# GCC 12 warns "may be used uninitialized" inside its own AVX-512 intrinsics
# (the undefined pass-through operand of the unmasked forms; GCC PR 105593,
# fixed in GCC 12.3). The AVX-512 pair kernel lives in forces.cpp.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
  set_source_files_properties(forces/forces.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

# The whole engine, for what sits above it (calibrator, command line, tests).
add_library(soilunit_engine INTERFACE)
target_link_libraries(soilunit_engine INTERFACE soilunit_lab soilunit_scenes soilunit_decks soilunit_assembly)

# Everything the engine links, transitively, must be free of NLopt and SQLite.
function(soilunit_collect_links target out)
  set(seen ${${out}})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  else()
    get_target_property(links ${target} LINK_LIBRARIES)
  endif()
  foreach(dep IN LISTS links)
    if(dep AND NOT dep IN_LIST seen)
      list(APPEND seen ${dep})
      if(TARGET ${dep})
        soilunit_collect_links(${dep} seen)
      endif()
    endif()
  endforeach()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
set(engine_links "")
soilunit_collect_links(soilunit_engine engine_links)
foreach(dep IN LISTS engine_links)
  if(dep MATCHES "[Nn][Ll]opt|[Ss][Qq][Ll]ite")
    message(FATAL_ERROR "soilunit_engine links ${dep}: the engine must not depend on NLopt or SQLite "
                        "(they belong to calibrator/ and library_db/)")
  endif()
endforeach()

# libsoilunit_engine: the DEM engine (no NLopt/SQLite dependency).
add_library(soilunit_engine
  core/materials.cpp
  core/particles.cpp
  core/domain.cpp
  core/walls.cpp
  core/simulation.cpp
  core/measure.cpp
  contact/relations.cpp
  neighbor/neighbor_list.cpp
  forces/forces.cpp
  forces/bond_forces.cpp
  io/json_reader.cpp
  io/scene_config.cpp
  io/output.cpp
  io/staged_dir.cpp
  scenes/bed_scene.cpp
  lab/specimen.cpp
  lab/cell_servo.cpp
  lab/periodic_tests.cpp
  lab/macro_properties.cpp
  lab/lab_config.cpp
  lab/lab_program.cpp
  lab/regular_packings.cpp
  lab/study.cpp
  lab/deposition.cpp
  lab/direct_shear.cpp
  lab/membrane.cpp
  lab/membrane_triaxial.cpp
)
target_include_directories(soilunit_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# GCC 12 warns "may be used uninitialized" inside its own AVX-512 intrinsics
# (the undefined pass-through operand of the unmasked forms; GCC PR 105593,
# fixed in GCC 12.3). The AVX-512 pair kernel lives in forces.cpp.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
  set_source_files_properties(forces/forces.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_link_libraries(soilunit_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json soilunit_version)

# The one command-line binary.
add_executable(soilunit
  app/main.cpp
  app/cmd_run.cpp
  app/cmd_bench.cpp
  app/cmd_lab.cpp
  app/cmd_shear.cpp
  app/lab_report.cpp
  app/cmd_study.cpp
  app/cmd_library.cpp
  app/library_export.cpp
)
target_compile_definitions(soilunit PRIVATE SOILUNIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(soilunit PRIVATE soilunit_engine soilunit_calibrator soilunit_library CLI11::CLI11)

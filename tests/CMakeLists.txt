include(GoogleTest)

# Each test file is its own executable so a crash names the file.
# soilunit_test(name files...): label "unit", the default suite.
# soilunit_validation_test(name files...): label "validation", the longer
# physics validation runs (ctest -L validation; CI runs both).
function(soilunit_labelled_test label name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE soilunit_engine GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SOILUNIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SOILUNIT_BINARY="$<TARGET_FILE:soilunit>")
  # Passive waiting: ctest runs two test processes on two cores, and spinning
  # OpenMP threads of one would starve the other.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()
function(soilunit_test name)
  soilunit_labelled_test(unit ${name} ${ARGN})
endfunction()
function(soilunit_validation_test name)
  soilunit_labelled_test(validation ${name} ${ARGN})
endfunction()

# No include runs upward between the layers (docs/architecture.md).
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/tests/check_layers.cmake)
set_tests_properties(layers PROPERTIES LABELS unit)
add_test(NAME layers_detects_upward_include
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}/tests/data/layers_upward -DMIN_INCLUDES=1
                 -P ${CMAKE_SOURCE_DIR}/tests/check_layers.cmake)
# All three of the fixture's violations, in file order (CMake's . also matches a newline).
set_tests_properties(layers_detects_upward_include PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "ground.hpp: layer 'core' includes \"step/simulation.hpp\" of layer 'step'.*foreign.hpp: the engine layer 'forces' includes <sqlite3.h>.*relative.hpp: includes \"../step/simulation.hpp\"")

soilunit_test(test_contact_kernels engine/contact_kernels_test.cpp)
soilunit_test(test_coefficients engine/coefficients_test.cpp)
soilunit_test(test_dialect engine/dialect_test.cpp)
soilunit_test(test_neighbor_list engine/neighbor_list_test.cpp)
soilunit_test(test_determinism engine/determinism_test.cpp)
soilunit_test(test_scene_config engine/scene_config_test.cpp)
soilunit_test(test_bed_scene engine/bed_scene_test.cpp)
soilunit_test(test_paired_ratios engine/paired_ratios_test.cpp)
target_include_directories(test_paired_ratios PRIVATE ${CMAKE_SOURCE_DIR}/cli)
soilunit_test(test_thread_shares engine/thread_shares_test.cpp)
soilunit_test(test_restitution verification/restitution_test.cpp)
soilunit_test(test_oblique_impact verification/oblique_impact_test.cpp)
soilunit_test(test_energy verification/energy_conservation_test.cpp)
soilunit_test(test_capillary verification/capillary_test.cpp)
soilunit_test(test_rolling verification/rolling_resistance_test.cpp)
soilunit_test(test_friction_direction verification/friction_direction_test.cpp)
soilunit_validation_test(test_regular_packings lab/regular_packings_test.cpp)
soilunit_test(test_lab_unit lab/lab_unit_test.cpp)
soilunit_validation_test(test_triaxial_validation lab/triaxial_validation_test.cpp)
soilunit_test(test_lab_cli lab/lab_cli_test.cpp)
soilunit_validation_test(test_packing_validation lab/packing_validation_test.cpp)
soilunit_test(test_lammps_deck decks/lammps_deck_test.cpp)
soilunit_test(test_liggghts_deck decks/liggghts_deck_test.cpp)
soilunit_test(test_lsdyna_deck decks/lsdyna_deck_test.cpp)
soilunit_test(test_lsdyna_triaxial_deck decks/lsdyna_triaxial_deck_test.cpp)
soilunit_test(test_library calibrator/library_test.cpp)
target_link_libraries(test_library PRIVATE soilunit_export)
soilunit_test(test_crosscheck calibrator/crosscheck_test.cpp)
target_link_libraries(test_crosscheck PRIVATE soilunit_library)
soilunit_test(test_convert calibrator/convert_test.cpp)
target_link_libraries(test_convert PRIVATE soilunit_calibrator)
soilunit_test(test_campaign calibrator/campaign_test.cpp)
target_link_libraries(test_campaign PRIVATE soilunit_calibrator)
soilunit_test(test_campaign_estimate calibrator/campaign_estimate_test.cpp)
target_link_libraries(test_campaign_estimate PRIVATE soilunit_calibrator)
soilunit_test(test_lockstep_searches calibrator/lockstep_searches_test.cpp)
target_link_libraries(test_lockstep_searches PRIVATE soilunit_calibrator)
soilunit_test(test_campaign_durability calibrator/campaign_durability_test.cpp)
target_link_libraries(test_campaign_durability PRIVATE soilunit_calibrator)
soilunit_test(test_hostile_input calibrator/hostile_input_test.cpp)
target_link_libraries(test_hostile_input PRIVATE soilunit_calibrator soilunit_export)
soilunit_test(test_input_fuzz fuzz/input_fuzz_test.cpp)
target_link_libraries(test_input_fuzz PRIVATE soilunit_calibrator)
soilunit_validation_test(test_fuzz_long fuzz/fuzz_validation_test.cpp)
target_link_libraries(test_fuzz_long PRIVATE soilunit_calibrator)
soilunit_validation_test(test_campaign_fault_sweep calibrator/campaign_fault_sweep_test.cpp)
target_link_libraries(test_campaign_fault_sweep PRIVATE soilunit_calibrator)
soilunit_test(test_study lab/study_test.cpp)
soilunit_test(test_hard_cases verification/hard_cases_test.cpp)
soilunit_test(test_direct_shear lab/direct_shear_test.cpp)
soilunit_test(test_membrane lab/membrane_test.cpp)
soilunit_validation_test(test_membrane_validation lab/membrane_validation_test.cpp)
soilunit_validation_test(test_direct_shear_validation lab/direct_shear_validation_test.cpp)
soilunit_validation_test(test_hard_cases_lab lab/hard_cases_validation_test.cpp)
soilunit_validation_test(test_dialect_triaxial lab/dialect_triaxial_validation_test.cpp)

# Other engines run for real (Debian's lammps and liggghts; scripts/setup.sh installs them):
# label "engines" (ctest -L engines; CI runs it).
function(soilunit_engines_test name)
  soilunit_labelled_test(engines ${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
endfunction()
soilunit_engines_test(test_lammps_dialect engines/lammps_dialect_test.cpp)
soilunit_engines_test(test_liggghts_dialect engines/liggghts_dialect_test.cpp)
soilunit_engines_test(test_export_snippets engines/export_snippets_test.cpp)
target_link_libraries(test_export_snippets PRIVATE soilunit_export)
soilunit_engines_test(test_crosscheck_lammps engines/crosscheck_lammps_test.cpp)
soilunit_engines_test(test_crosscheck_liggghts engines/crosscheck_liggghts_test.cpp)
soilunit_engines_test(test_assembly_lammps engines/assembly_lammps_test.cpp)

# MPI campaigns run for real under OpenMPI's mpirun (scripts/setup.sh
# installs it): label "mpi" (ctest -L mpi; CI runs it).
if(MPI_CXX_FOUND)
  soilunit_labelled_test(mpi test_mpi_campaign calibrator/mpi_campaign_test.cpp)
  target_link_libraries(test_mpi_campaign PRIVATE soilunit_calibrator)
endif()
soilunit_test(test_suggest calibrator/suggest_test.cpp)
target_link_libraries(test_suggest PRIVATE soilunit_calibrator)
soilunit_test(test_measured_curves calibrator/measured_curves_test.cpp)
target_link_libraries(test_measured_curves PRIVATE soilunit_calibrator)
soilunit_test(test_full_size_check calibrator/full_size_check_test.cpp)
target_link_libraries(test_full_size_check PRIVATE soilunit_calibrator)
soilunit_test(test_assembly assembly/assembly_test.cpp)
soilunit_test(test_assemble_cli assembly/assemble_cli_test.cpp)
soilunit_validation_test(test_stiff_settle_validation assembly/stiff_settle_validation_test.cpp)

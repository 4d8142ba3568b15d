# The one command-line binary, above every library of the project. It lands
# at build/soilunit whatever the source layout.
add_executable(soilunit
  main.cpp
  exit_codes.cpp
  mpi_campaign.cpp
  rank_dispatcher.cpp
  cmd_run.cpp
  cmd_bench.cpp
  cmd_lab.cpp
  cmd_shear.cpp
  lab_report.cpp
  cmd_study.cpp
  cmd_library.cpp
  calibrate_dry_run.cpp
  cmd_crosscheck.cpp
  cmd_convert.cpp
  cmd_suggest.cpp
  cmd_fullsize.cpp
  cmd_assemble.cpp
  cmd_geostatic.cpp
  geostatic_report.cpp
)
set_target_properties(soilunit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(soilunit PRIVATE SOILUNIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(soilunit PRIVATE soilunit_engine soilunit_calibrator soilunit_library soilunit_export
                      CLI11::CLI11)

# MPI campaigns (`mpirun -np K soilunit calibrate`, cli/mpi_campaign.hpp)
# where MPI was found (the top-level CMakeLists.txt).
if(MPI_CXX_FOUND)
  target_link_libraries(soilunit PRIVATE MPI::MPI_CXX)
  target_compile_definitions(soilunit PRIVATE SOILUNIT_HAVE_MPI)
endif()

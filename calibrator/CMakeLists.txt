# libsoilunit_calibrator: targets, the NLopt-driven campaign loop, soil-unit rows.
find_package(NLopt REQUIRED CONFIG)
add_library(soilunit_calibrator target.cpp evaluation_results.cpp campaign.cpp lockstep_searches.cpp campaign_estimate.cpp evaluation_farm.cpp crosscheck.cpp gaussian_process.cpp suggest.cpp
            measured_curves.cpp full_size_check.cpp assembly_scene.cpp
            dialect_conversion_of_target.cpp)
target_include_directories(soilunit_calibrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(soilunit_calibrator PUBLIC soilunit_engine soilunit_library NLopt::nlopt)

# libsoilunit_library: the SQLite soil-unit library (campaigns, evaluations,
# soil units, curves). Depends on SQLite and nlohmann-json only.
find_package(SQLite3 REQUIRED)
add_library(soilunit_library sqlite_handle.cpp library.cpp campaign_lock.cpp fault_points.cpp process_identity.cpp)
target_include_directories(soilunit_library PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(soilunit_library PUBLIC SQLite::SQLite3 nlohmann_json::nlohmann_json soilunit_version)

# libsoilunit_export: library rows as tables for people and as input for
# other DEM codes. Reads the engine's contact relations to convert the
# report's terms (export/library_export.hpp).
add_library(soilunit_export export/library_export.cpp)
target_link_libraries(soilunit_export PUBLIC soilunit_library soilunit_contact)

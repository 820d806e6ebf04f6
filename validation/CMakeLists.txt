# validate-against-sumo: the only target that links libsumo (Debian's sumo package). Without SUMO the
# program still builds and says at run time that SUMO is missing; the rest of the project never needs it.
find_package(SUMO CONFIG QUIET PATHS /usr/share/sumo/cmake)

add_library(fastsim_validation case.cpp capacity.cpp fastsim_side.cpp figures.cpp policy_case.cpp report.cpp
            child_processes.cpp gain_table.cpp breakdown_table.cpp sampling.cpp)
target_link_libraries(fastsim_validation PUBLIC fastsim_sim fastsim_control fastsim_ppo)

add_executable(validate-against-sumo validate_against_sumo.cpp validate_options.cpp)
target_compile_definitions(validate-against-sumo PRIVATE FASTSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(validate-against-sumo PRIVATE fastsim_validation CLI11::CLI11)
if(SUMO_FOUND)
  message(STATUS "SUMO found: validate-against-sumo links libsumo")
  target_sources(validate-against-sumo PRIVATE sumo_side.cpp)
  target_link_libraries(validate-against-sumo PRIVATE SUMO::libsumocpp)
  set(FASTSIM_HAVE_SUMO ON PARENT_SCOPE)
else()
  message(STATUS "SUMO not found: validate-against-sumo will report that SUMO is missing")
  target_sources(validate-against-sumo PRIVATE sumo_missing.cpp)
  set(FASTSIM_HAVE_SUMO OFF PARENT_SCOPE)
endif()

# Classical controllers (SPEC 8): they act on a world only through the simulator's commands and read
# only detectors; the ALINEA law itself is simulator-agnostic (validation/ drives SUMO with it).
add_library(fastsim_control
  alinea.cpp
  meter.cpp
  stagger.cpp
  stagger_meter.cpp
)
target_link_libraries(fastsim_control PUBLIC fastsim_sim)

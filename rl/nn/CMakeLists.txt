# The neural network: layers, the actor-critic, optimiser, checkpoints (Eigen, hand-written backward).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# libxsmm (Debian libxsmm-dev, static): the JIT kernels of the network's float products (gemm.hpp).
find_path(LIBXSMM_INCLUDE_DIR libxsmm.h)
find_library(LIBXSMM_LIBRARY NAMES libxsmm.a xsmm)
find_library(LIBXSMM_NOBLAS_LIBRARY NAMES libxsmmnoblas.a xsmmnoblas)
if(NOT LIBXSMM_INCLUDE_DIR OR NOT LIBXSMM_LIBRARY OR NOT LIBXSMM_NOBLAS_LIBRARY)
  message(FATAL_ERROR "libxsmm not found: run scripts/install_deps.sh (Debian package libxsmm-dev)")
endif()
add_library(fastsim_nn
  actor_critic.cpp
  adam.cpp
  checkpoint.cpp
  gemm.cpp
  gemm_blocking.cpp
)
target_include_directories(fastsim_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(fastsim_nn PRIVATE ${LIBXSMM_INCLUDE_DIR})
target_link_libraries(fastsim_nn PUBLIC Eigen3::Eigen fastsim_common OpenMP::OpenMP_CXX
  PRIVATE ${LIBXSMM_LIBRARY} ${LIBXSMM_NOBLAS_LIBRARY} ${CMAKE_DL_LIBS} Threads::Threads m)

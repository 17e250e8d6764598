# Coherent point drift (Myronenko & Song, TPAMI 2010): the deformable
# registration T2 <- DReg(P_explore, P_a) of the paper's section 4. Off the
# haptic thread (the modeler); see docs/registration.md. A room of libvfix
# (engine/CMakeLists.txt; its links: engine/layers.cmake).
set(_register_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/cpd.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpd_transform.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpd_rigid_affine.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpd_nonrigid.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gauss_sum.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gaussian_kernel.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kd_tree.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/low_rank_kernel.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/normalisation.cpp)
# The section-4 pipeline on top of CPD: the model update and the modeler
# thread that runs it.
vfix_engine_room(register ${_register_sources}
  ${CMAKE_CURRENT_SOURCE_DIR}/model_update.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_updater.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/surface_field.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/digitised_curve.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nicp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/quality.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/partial_cpd.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/registration.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rigid_start.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/surface_registration.cpp)
# NLopt: the rigid start's global search (rigid_start.cpp).
target_link_libraries(vfix_register PRIVATE NLopt::nlopt)
# Alone too: their file-local helpers (rotation_of, mm, pct, ...) share
# names with surface_field.cpp's or could with any file of a unity batch.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/rigid_start.cpp ${CMAKE_CURRENT_SOURCE_DIR}/quality.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# nicp.cpp alone too (its file-local helpers: to_points, Pair, Weight).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/nicp.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Compiled alone: the numeric kernels here are edited and tuned often, and a
# change to one should not rebuild a unity batch of the pipeline's files.
set_source_files_properties(${_register_sources} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

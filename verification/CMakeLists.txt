# Heavy headers (Eigen, FCL, OMPL, urdfdom, assimp) stay inside this library's .cc files and
# internal/ headers; verify.h is all that other libraries see.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(pugixml REQUIRED)

add_library(lr_verification
  certified_motion.cc
  collision_distance.cc
  collision_prefilter.cc
  collision_world.cc
  detour.cc
  ik_closed_form.cc
  kinematic_cell.cc
  kinematic_cell_jobs.cc
  kinematics.cc
  link_graph.cc
  motion.cc
  segment_sweep.cc
  self_collision_sampler.cc
  verify.cc
  workcell_world.cc
)
target_include_directories(lr_verification PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${OMPL_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
# Verification reads frontend only (the layering of the folders): the workcell comes resolved
# (frontend/workcell_value.h), what the models ask of it as KinematicDemands (verify.h).
target_link_libraries(lr_verification
  PUBLIC lr_frontend lr_robot_description
  PRIVATE Eigen3::Eigen fcl ${OMPL_LIBRARIES} ${urdfdom_LIBRARIES} assimp::assimp pugixml::pugixml)

# The robot description loader (internal/urdf_loader.h says what each file reads): a library of
# its own, without FCL and OMPL, so that the fuzz targets of tests/fuzz/ build it alone.
add_library(lr_robot_description
  drake_filters.cc
  mesh.cc
  robot_model.cc
  srdf.cc
  urdf_build.cc
  urdf_chain.cc
  urdf_joints.cc
  urdf_links.cc
  urdf_open.cc
  urdf_paths.cc
  urdf_read.cc
  urdf_tree.cc
  xacro.cc
  xml_file.cc
)
target_include_directories(lr_robot_description PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(lr_robot_description
  PUBLIC lr_frontend
  PRIVATE Eigen3::Eigen ${urdfdom_LIBRARIES} assimp::assimp pugixml::pugixml)

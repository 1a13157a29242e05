set(sources test_distance.cpp test_hull_support.cpp test_scene.cpp test_world.cpp test_kept_apart.cpp)
if(DCGPLAN_HAVE_ROBOTS)
  list(APPEND sources test_mesh.cpp)  # third-party meshes (Panda, iiwa)
endif()
dcgplan_test(test_geometry
  SOURCES ${sources}
  LIBS dcgplan::geometry)

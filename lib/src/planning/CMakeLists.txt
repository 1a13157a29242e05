find_package(Threads REQUIRED)
dcgplan_module(planning SOURCES planner.cpp path_simulation.cpp shortcut.cpp target_sampler.cpp
  ompl/spaces.cpp ompl/ompl_planners.cpp
  DEPENDS dcgplan::control Threads::Threads)
# OMPL stays inside the library: no public header includes it.
target_include_directories(dcgplan_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(dcgplan_planning PRIVATE ${OMPL_LIBRARIES})

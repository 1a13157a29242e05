dcgplan_module(execute
  SOURCES perturbation.cpp motion.cpp closed_loop.cpp open_loop.cpp execute.cpp
  DEPENDS dcgplan::scenario dcgplan::control dcgplan::planning dcgplan::io dcgplan::verify dcgplan::run)
target_link_libraries(dcgplan_execute PRIVATE nlohmann_json::nlohmann_json)

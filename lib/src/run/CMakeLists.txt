dcgplan_module(run
  SOURCES run.cpp
  DEPENDS dcgplan::scenario dcgplan::control dcgplan::planning dcgplan::io dcgplan::verify)

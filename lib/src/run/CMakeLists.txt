dcgplan_module(run
  SOURCES run.cpp independent_check.cpp diagnosis.cpp
  DEPENDS dcgplan::scenario dcgplan::control dcgplan::planning dcgplan::io dcgplan::verify dcgplan::crosscheck)

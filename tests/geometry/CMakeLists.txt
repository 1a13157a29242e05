dcgplan_test(test_geometry
  SOURCES test_distance.cpp
  LIBS dcgplan::geometry)

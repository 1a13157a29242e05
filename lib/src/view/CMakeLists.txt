# The page template is compiled in (a generated header), so an installed dcgplan needs no source
# tree. three.js is not: dcgplan view reads Debian's libjs-three when it writes a page (the folder
# found here is the default; docs/viewer.md says why).
set(template_file ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${template_file})
file(READ ${template_file} DCGPLAN_VIEWER_TEMPLATE)
configure_file(view_template.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/view_template.hpp @ONLY)

find_path(DCGPLAN_THREE_JS_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          DOC "Folder of three.min.js and examples/js/controls/OrbitControls.js (Debian: libjs-three)")
if(NOT DCGPLAN_THREE_JS_DIR)
  message(STATUS "three.js not found (Debian package libjs-three): dcgplan view will look in /usr/share/javascript/three "
                 "or $DCGPLAN_THREE_DIR when it runs")
  set(three_dir /usr/share/javascript/three)
else()
  set(three_dir ${DCGPLAN_THREE_JS_DIR})
endif()

dcgplan_module(view
  SOURCES scene.cpp page.cpp gltf.cpp csv.cpp joint_trajectory.cpp products.cpp
  DEPENDS dcgplan::core dcgplan::kinematics dcgplan::geometry dcgplan::scenario dcgplan::modes dcgplan::io Eigen3::Eigen)
target_include_directories(dcgplan_view PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dcgplan_view PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(dcgplan_view PRIVATE DCGPLAN_THREE_JS_DIR="${three_dir}")

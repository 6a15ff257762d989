# URDF → MJCF conversion and an independent URDF forward-kinematics walk (used to cross-check MuJoCo).
add_library(tangle_modelgen
  urdf2mjcf.cpp
  urdf_chain.cpp)
tangle_target_defaults(tangle_modelgen)
target_link_libraries(tangle_modelgen PUBLIC tangle_sim urdfdom::urdfdom_model Eigen3::Eigen)
# urdf2mjcf.cpp includes <tinyxml.h> itself (the file order of <joint> elements), so TinyXML is
# declared here rather than taken from urdfdom's link interface. Debian: libtinyxml-dev.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET GLOBAL tinyxml)
target_link_libraries(tangle_modelgen PRIVATE PkgConfig::TINYXML)

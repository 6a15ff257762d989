# Off-screen rendering. Only gl_context_osmesa.cpp knows about OSMesa.
add_library(tangle_render
  antialias.cpp
  gl_context_osmesa.cpp
  renderer.cpp
  png_writer.cpp
  quality.cpp
  video.cpp)
tangle_target_defaults(tangle_render)
target_link_libraries(tangle_render PUBLIC tangle_exec tangle_sim PRIVATE PkgConfig::OSMESA PNG::PNG)

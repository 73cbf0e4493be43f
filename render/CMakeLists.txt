# The headless renderer: reads H5MD snapshots (granular_h5md only, never the simulator)
# and draws them with OpenGL 4.5 core through OSMesa or EGL surfaceless, PNG via libpng.
if(NOT GRANULAR_WITH_RENDER)
  return()
endif()

find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
# The labels' face (Debian package fonts-dejavu-core).
find_file(GRANULAR_FONT_FILE DejaVuSansMono.ttf PATHS /usr/share/fonts/truetype/dejavu REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)  # gone in Mesa >= 25.1: EGL then only

add_library(granular_render STATIC
  gl_api.cpp gl_context.cpp gl_context_osmesa.cpp gl_context_egl.cpp
  peculiar_momentum.cpp periodic_images.cpp colour.cpp font.cpp
  frame_list.cpp panel.cpp scene.cpp renderer.cpp image_png.cpp render_job.cpp)
target_include_directories(granular_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granular_render PUBLIC granular_h5md PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG Freetype::Freetype)
target_compile_definitions(granular_render PRIVATE GRANULAR_FONT_FILE="${GRANULAR_FONT_FILE}")
if(OSMESA_FOUND)
  target_compile_definitions(granular_render PRIVATE GRANULAR_HAVE_OSMESA)
  target_link_libraries(granular_render PRIVATE PkgConfig::OSMESA)
endif()

# Render-time benchmark (not a test): N = 30000 random packing at 2048 x 2048.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench granular_render)

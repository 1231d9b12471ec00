# sph_render: OpenGL 4.5 core (direct state access) on GLFW windows or headless EGL, plus the viewer and
# the headless frame writer. The GL loader is generated at configure time by Debian's glad 2
# (/usr/bin/glad from python3-glad, --reproducible so it never downloads the spec).
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

find_program(SPH_GLAD glad PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_GLAD)
  message(FATAL_ERROR "glad not found: install python3-glad (tools/setup.sh does)")
endif()
set(SPH_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${SPH_GLAD_DIR}/src/gl.c ${SPH_GLAD_DIR}/include/glad/gl.h
  COMMAND ${SPH_GLAD} --api gl:core=4.5 --out-path ${SPH_GLAD_DIR} --reproducible --quiet c
  COMMENT "Generating the OpenGL 4.5 core loader with glad"
  VERBATIM)
add_library(sph_glad STATIC ${SPH_GLAD_DIR}/src/gl.c)
target_include_directories(sph_glad PUBLIC ${SPH_GLAD_DIR}/include)

# Shaders are embedded as string literals generated from render/shaders/*.glsl.
set(SPH_SHADERS sphere_impostor.vert sphere_impostor.frag sphere_mesh.vert sphere_mesh.frag mesh.vert mesh.frag
                text.vert text.frag fullscreen.vert lighting.glsl mesh_lit.vert mesh_lit.frag shadow_depth.vert
                shadow_depth.frag fluid_depth.frag fluid_thickness.frag fluid_smooth.frag fluid_composite.frag
                tonemap.frag background.frag caustic_photon.vert caustic_photon.frag gaussian_blur.frag
                ellipsoid_impostor.vert fluid_depth_ellipsoid.frag fluid_thickness_ellipsoid.frag
                steam_light.comp steam_march.frag steam_composite.frag)
set(SPH_SHADER_SOURCES)
foreach(shader ${SPH_SHADERS})
  set(in ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader})
  string(REPLACE "." "_" var ${shader})
  set(out ${CMAKE_BINARY_DIR}/shaders/${var}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${in} -DOUT=${out} -DVAR=k_${var} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake
    DEPENDS ${in} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake VERBATIM)
  list(APPEND SPH_SHADER_SOURCES ${out})
endforeach()

add_library(sph_render STATIC
  gl/gl_context.cpp
  gl/program.cpp
  gl/mapped_ring.cpp
  gl/render_target.cpp
  fluid/fluid_renderer.cpp
  fluid/caustic_renderer.cpp
  fluid/anisotropy.cpp
  fluid/steam_renderer.cpp
  spheres/sphere_renderer.cpp
  spheres/icosphere.cpp
  mesh/mesh_renderer.cpp
  scene/camera.cpp
  scene/collider_meshes.cpp
  scene/text_overlay.cpp
  scene/scene_renderer.cpp
  scene/realistic_renderer.cpp
  capture/frame_capture.cpp
  ${SPH_SHADER_SOURCES}
)
target_include_directories(sph_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/shaders)
target_link_libraries(sph_render PUBLIC sph_solver sph_glad glfw OpenGL::EGL OpenGL::OpenGL)

# The viewer's panel: Dear ImGui from Debian's libimgui-dev (a static library with its GLFW and OpenGL 3
# back ends, found by pkg-config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_executable(teapour_view app/viewer_main.cpp app/viewer_panel.cpp)
target_link_libraries(teapour_view PRIVATE sph_render PkgConfig::IMGUI)
add_executable(teapour_render app/headless_main.cpp)
target_link_libraries(teapour_render PRIVATE sph_render)
set_target_properties(teapour_view teapour_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The flags the programs share are defined once, in tools/cli_options.h (CLI11, header-only).
find_package(CLI11 REQUIRED)
foreach(app teapour_view teapour_render)
  target_link_libraries(${app} PRIVATE CLI11::CLI11)
  target_include_directories(${app} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
endforeach()

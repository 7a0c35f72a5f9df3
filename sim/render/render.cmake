# Off-screen rendering back ends: included by sim/render/CMakeLists.txt after quadloop_sim_render.
# The OpenGL back ends (libOSMesa, libEGL) are opened at run time with dlopen by
# sim/render_context.cc, not linked: MuJoCo 2.2.2 binds GL through whichever
# eglGetProcAddress / OSMesaGetProcAddress is loaded, so only the chosen back end may be loaded.
# Their headers are needed at compile time (libosmesa6-dev, libegl-dev); PNG frames use zlib.
find_path(QUADLOOP_OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_path(QUADLOOP_EGL_INCLUDE_DIR EGL/egl.h REQUIRED)
find_package(ZLIB REQUIRED)
target_include_directories(quadloop_sim_render PRIVATE ${QUADLOOP_OSMESA_INCLUDE_DIR}
                           ${QUADLOOP_EGL_INCLUDE_DIR})
target_link_libraries(quadloop_sim_render PRIVATE ZLIB::ZLIB ${CMAKE_DL_LIBS})

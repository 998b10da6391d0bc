find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

visform_library(render
  SOURCES src/camera.cpp src/egl_context.cpp src/marker_textures.cpp src/renderer.cpp src/shader_cache.cpp
          src/scene_mesh.cpp src/sensor_effects.cpp
  DEPS visform::core visform::markers Eigen3::Eigen opencv_core opencv_imgproc)
target_link_libraries(visform_render PRIVATE OpenGL::OpenGL OpenGL::EGL)
target_include_directories(visform_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Synthetic scenes: the Kinect-like renderer (tests and `cairn synth`) and Bullet physics.

# Bullet in double precision: Debian's libbullet-dev ships both builds; the *-float64 libraries
# must be used with BT_USE_DOUBLE_PRECISION (BulletConfig-float64.cmake says so, but its config
# mode lists BulletInverseDynamics-float64, which is not installed). Only physics_world.cpp
# includes Bullet; no other cairn library may link the single-precision cairn_bullet into the same
# process (same symbol names, different layouts).
set(_cairn_bullet64_libs)
foreach(_lib BulletDynamics BulletCollision LinearMath)
  find_library(CAIRN_${_lib}_FLOAT64 NAMES ${_lib}-float64 REQUIRED)
  list(APPEND _cairn_bullet64_libs ${CAIRN_${_lib}_FLOAT64})
endforeach()
add_library(cairn_bullet_double INTERFACE)
target_include_directories(cairn_bullet_double SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(cairn_bullet_double INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(cairn_bullet_double INTERFACE ${_cairn_bullet64_libs})
cairn_internal_target(cairn_bullet_double)

cairn_add_library(synthetic SOURCES
  src/camera.cpp
  src/ray_cast.cpp
  src/renderer.cpp
  src/scene_builder.cpp
  src/physics.cpp
  src/physics_world.cpp
  src/scene_generator.cpp
  PUBLIC cairn::core
  PRIVATE cairn_bullet_double
)

# PCL is used only inside these .cpp files (PRIVATE); public headers are PCL-free.
add_library(cairn_perception
  src/primitive_distribution.cpp
  src/probabilistic_scene.cpp
  src/depth_image.cpp
  src/normal_estimation.cpp
  src/minimal_fits.cpp
  src/cpu_features.cpp
  src/fit_kernels.cpp
  src/selection.cpp
  src/primitive_scoring.cpp
  src/extent_completion.cpp
  src/state_alignment.cpp
  src/primitive_fitter.cpp
  src/label_scheme.cpp
  src/pcd_io.cpp
  src/pcd_header.cpp
  src/pcd_tokens.cpp
  src/lzf.cpp
  src/table_fitter.cpp
  src/scene_loader.cpp
  src/segmentation.cpp
  src/segmentation_matching.cpp
)
add_library(cairn::perception ALIAS cairn_perception)
set_target_properties(cairn_perception PROPERTIES EXPORT_NAME perception OUTPUT_NAME cairn_perception)
target_include_directories(cairn_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_perception PUBLIC cairn::core PRIVATE cairn_pcl Threads::Threads)
install(TARGETS cairn_perception EXPORT cairnTargets)
# The scoring and fit kernels vectorize only without errno on sqrt and with non-trapping compares (both
# leave every computed value unchanged; no reassociation).
set_source_files_properties(src/primitive_scoring.cpp src/fit_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

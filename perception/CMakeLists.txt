# PCL is used only inside these .cpp files (PRIVATE); public headers are PCL-free.
cairn_add_library(perception SOURCES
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
  src/fit_memory.cpp
  src/label_scheme.cpp
  src/pcd_io.cpp
  src/pcd_header.cpp
  src/pcd_tokens.cpp
  src/lzf.cpp
  src/table_fitter.cpp
  src/scene_loader.cpp
  src/segmentation.cpp
  PUBLIC cairn::core
  PRIVATE cairn_pcl Threads::Threads
)
# The scoring and fit kernels vectorize only without errno on sqrt and with non-trapping compares (both
# leave every computed value unchanged; no reassociation).
set_source_files_properties(src/primitive_scoring.cpp src/fit_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

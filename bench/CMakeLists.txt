# Google Benchmark programs: they print figures and ratios; nothing here is a test.
add_executable(synth_benchmark synth_benchmark.cpp)
target_link_libraries(synth_benchmark PRIVATE cairn::synthetic benchmark::benchmark)
add_executable(support_benchmark support_benchmark.cpp)
target_link_libraries(support_benchmark PRIVATE cairn::pipeline benchmark::benchmark)
target_compile_definitions(support_benchmark PRIVATE CAIRN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_executable(fit_benchmark fit_benchmark.cpp)
target_link_libraries(fit_benchmark PRIVATE cairn::perception cairn::synthetic cairn_pcl benchmark::benchmark)
target_compile_definitions(fit_benchmark PRIVATE CAIRN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_executable(removal_benchmark removal_benchmark.cpp)
target_link_libraries(removal_benchmark PRIVATE cairn::reasoning cairn::perception cairn::synthetic benchmark::benchmark)
# The scenes of the removal tests (tests/reasoning/removal_scenes.h).
target_include_directories(removal_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Issue 7: support-graph topic latency (cairn vs raw Fast DDS, SHM and UDP), cloud -> plan.
add_executable(dds_benchmark dds_benchmark.cpp)
target_link_libraries(dds_benchmark PRIVATE cairn::components benchmark::benchmark)
target_compile_definitions(dds_benchmark PRIVATE CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Issue 8: grasp planning time per step and for a 16-object schedule (goal <= 1 s).
add_executable(planner_benchmark planner_benchmark.cpp)
target_link_libraries(planner_benchmark PRIVATE cairn::planner cairn::reasoning cairn::synthetic benchmark::benchmark)
target_include_directories(planner_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The processes' memory policy (core/process_memory.h) in every benchmark.
foreach(benchmark synth_benchmark support_benchmark fit_benchmark removal_benchmark dds_benchmark
                  planner_benchmark)
  target_sources(${benchmark} PRIVATE memory_policy.cpp)
  target_link_libraries(${benchmark} PRIVATE cairn::core)
endforeach()
# Issue 20: the scene report of a 16-object mOSD scene (goal < 1 s, < 5 MB).
add_executable(report_benchmark report_benchmark.cpp memory_policy.cpp)
target_link_libraries(report_benchmark PRIVATE cairn::report cairn::core benchmark::benchmark)
target_compile_definitions(report_benchmark PRIVATE CAIRN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
# Issue 18: a step's re-perception reusing unchanged fits against a fresh perception.
add_executable(reperception_benchmark reperception_benchmark.cpp memory_policy.cpp)
target_link_libraries(reperception_benchmark PRIVATE cairn::eval cairn::pipeline cairn::core benchmark::benchmark)

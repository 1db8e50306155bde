# benchmark programs (not tests): each bench/<name>.cpp becomes bench_<name>
file(GLOB benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(b ${benches})
  get_filename_component(bname ${b} NAME_WE)
  add_executable(bench_${bname} ${b})
  target_link_libraries(bench_${bname} PRIVATE graspsim_lua benchmark::benchmark)
  target_compile_options(bench_${bname} PRIVATE ${GRASPSIM_WARNINGS})
  target_compile_definitions(bench_${bname} PRIVATE
    GRASPSIM_SHARED_MESHES_DIR="${GRASPSIM_SOURCE_DIR}/../shared/meshes")
endforeach()

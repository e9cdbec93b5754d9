# The renderer proper: job, camera, BVH, lights, BSDFs, path tracer and the image loop.
add_library(mcrt_render
  adaptive.cpp
  bsdf.cpp
  camera.cpp
  embree_scene.cpp
  job.cpp
  lights.cpp
  path_tracer.cpp
  render_image.cpp
  renderer.cpp
  shadow_batch.cpp
)
target_link_libraries(mcrt_render PUBLIC mcrt_util mcrt_samplers mcrt_scene mcrt_image embree Threads::Threads)

mcrt_add_test(render_test adaptive_test.cpp emitter_visibility_test.cpp integrator_test.cpp job_test.cpp lights_test.cpp
  configuration_matrix_test.cpp packets_test.cpp ray_offset_test.cpp stability_test.cpp dimension_map_test.cpp mis_test.cpp multi_light_test.cpp
  partial_sets_test.cpp sampling_pdf_test.cpp)
target_link_libraries(render_test PRIVATE mcrt_render)

# libFuzzer harness: configure with clang, -DMCRT_FUZZ=ON -DMCRT_SANITIZE=ON (scripts/sanitize-and-fuzz.sh).
# The parser validates sampler specs too, so the samplers are instrumented as well.
if(MCRT_FUZZ)
  mcrt_add_fuzzer(fuzz_job_parser fuzz_job_parser.cpp mcrt_render mcrt_samplers)
endif()

# The samplers: pure functions of (pixel, sample index, dimension, seed); see docs/samplers.md.
add_library(mcrt_samplers STATIC
  make_sampler.cpp
  independent_sampler.cpp
  stratified_sampler.cpp
  multijitter_sampler.cpp
  latin_hypercube_sampler.cpp
  radical_inverse.cpp
  halton_sampler.cpp
  sobol_direction_numbers.cpp
  sobol_matrices.cpp
  sobol_sampler.cpp
  zsobol_sampler.cpp
  padded_sobol_sampler.cpp
  discrepancy.cpp
  integrands.cpp)
target_link_libraries(mcrt_samplers PUBLIC mcrt_util)

mcrt_add_test(samplers_test
  make_sampler_test.cpp
  sampler_contract_test.cpp
  independent_sampler_test.cpp
  stratified_sampler_test.cpp
  multijitter_sampler_test.cpp
  latin_hypercube_sampler_test.cpp
  halton_sampler_test.cpp
  sobol_sampler_test.cpp
  zsobol_sampler_test.cpp
  padded_sobol_sampler_test.cpp
  discrepancy_test.cpp
  distribution_test.cpp
  hashed_permutation_test.cpp
  unbiasedness_test.cpp)
target_link_libraries(samplers_test PRIVATE mcrt_samplers)
target_compile_definitions(samplers_test PRIVATE
  MCRT_SAMPLERS_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")

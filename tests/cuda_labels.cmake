# Included by CTest after the discovered GoogleTest tests (tests/CMakeLists.txt): the tests
# that compare the CUDA path with the CPU one carry the label "cuda". They skip, saying so,
# where no CUDA device is present (every machine here); on a GPU machine `ctest -L cuda`
# runs just them.
set_tests_properties(BodyForwardGpu.CudaMatchesCpu Transform.TensorMatchesEigenOnCuda PROPERTIES LABELS cuda)

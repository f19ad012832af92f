# Included by CTest after the discovered GoogleTest tests (tests/CMakeLists.txt): the soak
# test runs for minutes, so it carries the label "soak" (ctest -L soak runs it alone,
# ctest -LE soak runs everything else). A name that was not discovered is ignored.
set_tests_properties(Soak.MixedTrafficKeepsTheServerServingAndBounded PROPERTIES LABELS soak)

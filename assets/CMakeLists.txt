# The shipped assets and the program that makes them. `vfix_make_assets DIR`
# writes phantom.stl (mm), ablation-path.csv (mm, on the surface) and
# ablation-path-digitised.csv (mm, noisy as a Faro-arm digitisation);
# a test checks that the shipped files are what the generator makes.
add_executable(vfix_make_assets generators/make_assets.cpp)
target_link_libraries(vfix_make_assets PRIVATE vfix_engine)
set_target_properties(vfix_make_assets PROPERTIES BUILD_RPATH "${PROJECT_BINARY_DIR}/lib")

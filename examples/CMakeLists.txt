# The examples, built against an installed wrsim: find_package(wrsim) (set CMAKE_PREFIX_PATH to
# the install prefix). tests/install.sh builds and runs them from the installed package.
cmake_minimum_required(VERSION 3.18)
project(wrsim_examples C CXX)
find_package(wrsim 0.3 REQUIRED)

foreach(ex harmonic receptance_fit random_measured repro bogie sleeper_passing)
  add_executable(${ex} ${ex}.c)
  target_link_libraries(${ex} PRIVATE wrsim::wrsim m)
endforeach()
add_executable(cxx_api cxx_api.cpp)
target_link_libraries(cxx_api PRIVATE wrsim::wrsim)
# The same program against the static library (pulls FFTW, LAPACKE, GSL, ... through the package).
add_executable(harmonic_static harmonic.c)
target_link_libraries(harmonic_static PRIVATE wrsim::wrsim_static m)

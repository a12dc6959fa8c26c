# CMake snippet: the satrise C ABI as the imported target satrise::satrise.
#
#   cargo build --release -p satrise-ffi            # target/release/libsatrise_ffi.a
#
#   set(SATRISE_ROOT /path/to/satrise)              # the repository
#   include(${SATRISE_ROOT}/crates/satrise-ffi/dist/satrise.cmake)
#   target_link_libraries(my_controller PRIVATE satrise::satrise)
#
# (In a ros2_control package: the same two lines in its CMakeLists.txt, and
# crates/satrise-ffi/cpp/satrise_controller.hpp shows where the update sits.)
if(NOT DEFINED SATRISE_ROOT)
  message(FATAL_ERROR "set SATRISE_ROOT to the satrise repository before including satrise.cmake")
endif()
if(NOT DEFINED SATRISE_PROFILE)
  set(SATRISE_PROFILE release)
endif()
find_package(Threads REQUIRED)
add_library(satrise::satrise STATIC IMPORTED)
set_target_properties(satrise::satrise PROPERTIES
  IMPORTED_LOCATION "${SATRISE_ROOT}/target/${SATRISE_PROFILE}/libsatrise_ffi.a"
  INTERFACE_INCLUDE_DIRECTORIES "${SATRISE_ROOT}/crates/satrise-ffi/include"
  INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};m")

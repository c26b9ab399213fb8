# One GoogleTest executable per folder: tests/<module>/*_test.cpp -> test_<module>.
# Labels: gpu for tests/gpu (lavapipe, validation on), window for tests/window
# (Xvfb), cpu for everything else.
find_package(GTest REQUIRED)
include(GoogleTest)

set(BTFTILE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder with test meshes and probes")

file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  if(module STREQUAL "gpu" OR module STREQUAL "window")
    if(NOT BTFTILE_GPU)
      continue()
    endif()
    set(label ${module})
  else()
    set(label cpu)
  endif()
  add_executable(test_${module} ${sources})
  # A module's tests link only that module, so one folder builds on its own.
  if(TARGET btftile_${module})
    target_link_libraries(test_${module} PRIVATE btftile_${module})
  else()
    target_link_libraries(test_${module} PRIVATE btftile_engine)
  endif()
  target_link_libraries(test_${module} PRIVATE GTest::gtest GTest::gtest_main btftile_warnings)
  if(module STREQUAL "cli")  # runs the btftile binary
    add_dependencies(test_${module} btftile)
  endif()
  if(label STREQUAL "gpu" OR label STREQUAL "window")
    target_link_libraries(test_${module} PRIVATE btftile_compute)
  endif()
  target_compile_definitions(test_${module} PRIVATE
    BTFTILE_SHARED_DIR="${BTFTILE_SHARED_DIR}"
    BTFTILE_BINARY="$<TARGET_FILE_DIR:test_${module}>/btftile")
  gtest_discover_tests(test_${module}
    PROPERTIES LABELS ${label}
    DISCOVERY_TIMEOUT 60)
endforeach()

# Scripted tests without a GoogleTest executable.
add_subdirectory(cluster)

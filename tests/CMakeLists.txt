# One GoogleTest binary per module (style.md §12).
add_library(comand_testing STATIC testing/test_util.cc)
target_include_directories(comand_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_testing PUBLIC GTest::gtest)
target_compile_definitions(comand_testing PRIVATE
  COMAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COMAND_BINARY_DIR="${PROJECT_BINARY_DIR}")

# Test data made by the tests themselves (a HumanML3D-layout folder).
add_library(comand_testing_data STATIC testing/humanml3d_folder.cc)
target_include_directories(comand_testing_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(comand_testing_data PUBLIC comand_synth comand_motion)

# Each module's tests live in their own folder with their own CMakeLists.
foreach(module core motion mocap text pipeline stages synth clusters tsne ik eval torch eval_torch matching fuzz)
  # The libtorch tests exist only when the torch stages are built.
  if(module MATCHES "torch$" AND NOT TARGET comand_torch)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

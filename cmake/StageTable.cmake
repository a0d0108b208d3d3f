# The generated stage table and code versions (pipeline/engine/stage_table.h).
#
# comand_generate_stage_table(STAGES name...) writes, under
# ${PROJECT_BINARY_DIR}/generated/:
#   stage_table.cc        (configure time) the StageTable() rows, in order
#   torch_stage_table.cc  (configure time) the torch stages' Run() entries
#   code_versions.cc      (build time) StageCodeVersion(): per stage the
#                         SHA-256 of the sources of its targets' closure
#   torch_plugin_abi.h    (build time) the plugin ABI stamp: a digest of the
#                         headers whose types cross the plugin boundary
# and sets COMAND_GENERATED_ENGINE_SRCS / COMAND_GENERATED_PLUGIN_SRCS in the
# caller's scope.

# The comand_* targets `target` links, transitively (itself included).
function(comand_link_closure target out)
  set(seen ${${out}})
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(NOT TARGET ${t} OR t IN_LIST seen)
      continue()
    endif()
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      set(t ${aliased})
    endif()
    if(NOT t MATCHES "^comand_")
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(type ${t} TYPE)
    set(deps)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(d ${t} LINK_LIBRARIES)
      if(d)
        list(APPEND deps ${d})
      endif()
    endif()
    get_target_property(d ${t} INTERFACE_LINK_LIBRARIES)
    if(d)
      list(APPEND deps ${d})
    endif()
    foreach(dep ${deps})
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" dep "${dep}")
      if(TARGET ${dep})
        list(APPEND todo ${dep})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# The source and header files of `targets`: every *.cc and *.h in the
# folders that hold their sources (and each target's own folder).
function(comand_target_files out)
  set(dirs)
  foreach(t ${ARGN})
    get_target_property(dir ${t} SOURCE_DIR)
    list(APPEND dirs ${dir})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      continue()
    endif()
    get_target_property(srcs ${t} SOURCES)
    foreach(s ${srcs})
      if(NOT IS_ABSOLUTE ${s})
        set(s ${dir}/${s})
      endif()
      get_filename_component(d ${s} DIRECTORY)
      list(APPEND dirs ${d})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES dirs)
  set(files)
  foreach(d ${dirs})
    if(d MATCHES "^${PROJECT_BINARY_DIR}")
      continue()
    endif()
    file(GLOB found CONFIGURE_DEPENDS ${d}/*.cc ${d}/*.h)
    list(APPEND files ${found})
  endforeach()
  list(REMOVE_DUPLICATES files)
  list(SORT files)
  set(${out} ${files} PARENT_SCOPE)
endfunction()

function(comand_generate_stage_table)
  cmake_parse_arguments(ARG "" "" "STAGES" ${ARGN})
  set(gen ${PROJECT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${gen})

  set(includes "")
  set(rows "")
  set(torch_includes "")
  set(torch_rows "")
  set(manifest "")
  set(all_files)
  foreach(s ${ARG_STAGES})
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/stages/${s}/${s}_stage.h)
      message(FATAL_ERROR "stage ${s}: stages/${s}/${s}_stage.h (declaring comand::stage::${s}::Spec()) is missing")
    endif()
    set(targets)
    set(torch false)
    if(TARGET comand_stage_${s})
      list(APPEND targets comand_stage_${s})
    endif()
    if(TARGET comand_stage_${s}_torch)
      list(APPEND targets comand_stage_${s}_torch)
      set(torch true)
      string(APPEND torch_includes "#include \"stages/${s}/${s}_stage.h\"\n")
      string(APPEND torch_rows "      {\"${s}\", &stage::${s}::Run},\n")
    elseif(COMAND_WITH_TORCH AND NOT TARGET comand_stage_${s})
      message(FATAL_ERROR "stage ${s}: its folder builds neither comand_stage_${s} nor comand_stage_${s}_torch")
    endif()
    if(NOT COMAND_WITH_TORCH AND EXISTS ${PROJECT_SOURCE_DIR}/stages/${s}/torch)
      set(torch true)  # a torch stage, not built in this configuration
    endif()
    string(APPEND includes "#include \"stages/${s}/${s}_stage.h\"\n")
    if(torch)
      string(APPEND rows "      {stage::${s}::Spec(), true, nullptr},\n")
    else()
      string(APPEND rows "      {stage::${s}::Spec(), false, &stage::${s}::Run},\n")
    endif()
    set(closure)
    foreach(t ${targets})
      comand_link_closure(${t} closure)
    endforeach()
    comand_target_files(files ${closure})
    list(APPEND all_files ${files})
    foreach(f ${files})
      file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
      string(APPEND manifest "${s} ${rel}\n")
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES all_files)

  set(COMAND_STAGE_INCLUDES "${includes}")
  set(COMAND_STAGE_ROWS "${rows}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/stage_table.cc.in ${gen}/stage_table.cc @ONLY)
  set(COMAND_STAGE_INCLUDES "${torch_includes}")
  set(COMAND_STAGE_ROWS "${torch_rows}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/torch_stage_table.cc.in ${gen}/torch_stage_table.cc @ONLY)

  # The manifest (stage, file) is what the version digests cover; a test
  # re-hashes a scratch copy with it (tests/pipeline/engine/code_version_test.cc).
  file(WRITE ${gen}/code_version_manifest.txt.new "${manifest}")
  configure_file(${gen}/code_version_manifest.txt.new ${gen}/code_version_manifest.txt COPYONLY)

  set(abi_headers
    ${PROJECT_SOURCE_DIR}/pipeline/engine/torch_plugin_api.h
    ${PROJECT_SOURCE_DIR}/pipeline/engine/stage.h
    ${PROJECT_SOURCE_DIR}/pipeline/engine/stage_table.h
    ${PROJECT_SOURCE_DIR}/pipeline/core/config.h
    ${PROJECT_SOURCE_DIR}/pipeline/core/json_io.h
    ${PROJECT_SOURCE_DIR}/pipeline/core/eigen_types.h
    ${PROJECT_SOURCE_DIR}/pipeline/core/checkpoint.h
    ${PROJECT_SOURCE_DIR}/pipeline/core/logging.h)
  # Two commands, so that a changed stage source regenerates (and
  # recompiles) only code_versions.cc, and the plugin's ABI stamp changes
  # only with the headers it covers.
  add_custom_command(
    OUTPUT ${gen}/code_versions.cc
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DMANIFEST=${gen}/code_version_manifest.txt
      -DOUT_VERSIONS=${gen}/code_versions.cc
      -P ${PROJECT_SOURCE_DIR}/cmake/code_versions.cmake
    DEPENDS ${all_files} ${gen}/code_version_manifest.txt
      ${PROJECT_SOURCE_DIR}/cmake/code_versions.cmake
    COMMENT "Stage code versions"
    VERBATIM)
  add_custom_command(
    OUTPUT ${gen}/torch_plugin_abi.h
    COMMAND ${CMAKE_COMMAND}
      -DOUT_ABI=${gen}/torch_plugin_abi.h
      "-DABI_HEADERS=${abi_headers}"
      "-DABI_SALT=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${Torch_VERSION}"
      -P ${PROJECT_SOURCE_DIR}/cmake/code_versions.cmake
    DEPENDS ${abi_headers} ${PROJECT_SOURCE_DIR}/cmake/code_versions.cmake
    COMMENT "Torch plugin ABI stamp"
    VERBATIM)
  add_custom_target(comand_generated DEPENDS ${gen}/code_versions.cc ${gen}/torch_plugin_abi.h)
  set(COMAND_GENERATED_ENGINE_SRCS ${gen}/stage_table.cc ${gen}/code_versions.cc PARENT_SCOPE)
  set(COMAND_GENERATED_PLUGIN_SRCS ${gen}/torch_stage_table.cc PARENT_SCOPE)
endfunction()

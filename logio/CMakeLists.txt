# hilrig::logio: LCM logs written and read by hilrig (logio/log.h), and the metadata that makes
# them self-describing: every LCM type of this build with its fingerprint and .lcm source is
# compiled in (lcm_types.cc, generated here from lcmtypes/*.lcm).
find_package(Threads REQUIRED)
file(GLOB _hilrig_lcm_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_hilrig_lcm_files})
set(HILRIG_LCM_INCLUDES "")
set(HILRIG_LCM_ENTRIES "")
foreach(_f ${_hilrig_lcm_files})
  get_filename_component(_n ${_f} NAME_WE)
  file(READ ${_f} _text)
  string(APPEND HILRIG_LCM_INCLUDES "#include \"hilrig/${_n}.hpp\"\n")
  string(APPEND HILRIG_LCM_ENTRIES
    "      {\"hilrig.${_n}\", hilrig::${_n}::getHash(), R\"hilrig_lcm(${_text})hilrig_lcm\"},\n")
endforeach()

find_package(Git QUIET)
set(HILRIG_GIT_DESCRIBE "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _describe
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND _describe)
    set(HILRIG_GIT_DESCRIBE "${_describe}")
  endif()
endif()
configure_file(src/lcm_types.cc.in ${CMAKE_CURRENT_BINARY_DIR}/lcm_types.cc @ONLY)

add_library(hilrig_logio STATIC src/log.cc ${CMAKE_CURRENT_BINARY_DIR}/lcm_types.cc)
add_library(hilrig::logio ALIAS hilrig_logio)
target_include_directories(hilrig_logio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hilrig_logio PUBLIC hilrig::lcmtypes Threads::Threads
  PRIVATE hilrig::warnings)
target_compile_features(hilrig_logio PUBLIC cxx_std_20)

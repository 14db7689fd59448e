# The LCM contract: every message that crosses a process boundary (README.md here lists the
# channels). lcm-gen runs at build time; C++ headers for the project, and a Java jar so that
# lcm-spy decodes every channel.
include(${CMAKE_CURRENT_SOURCE_DIR}/LcmGen.cmake)

option(HILRIG_LCM_JAVA "Build the Java jar of the LCM types (for lcm-spy) and its check" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

# One file per type, named after it.
set(hilrig_lcm_files
  vehicle_state_t.lcm
  driver_input_t.lcm
  ecu_brake_t.lcm
  steering_feedback_t.lcm
  frame_stats_t.lcm
  heartbeat_t.lcm
  state_override_t.lcm
  state_override_status_t.lcm
  rig_event_t.lcm
  frame_ack_t.lcm
  can_frames_t.lcm
  can_stats_t.lcm
  log_meta_t.lcm
  abs_state_t.lcm)

set(hilrig_lcm_cpp_dir ${CMAKE_BINARY_DIR}/lcmtypes/cpp)
set(hilrig_lcm_java_dir ${CMAKE_BINARY_DIR}/lcmtypes/java)
set(gen_java_args "")
if(HILRIG_LCM_JAVA)
  set(gen_java_args JPATH ${hilrig_lcm_java_dir} JAVA_SOURCES hilrig_lcm_java_sources)
endif()
hilrig_lcm_gen(FILES ${hilrig_lcm_files}
  CPP_HPATH ${hilrig_lcm_cpp_dir} CPP_HEADERS hilrig_lcm_cpp_headers
  ${gen_java_args}
  TYPES hilrig_lcm_types)

add_custom_target(hilrig_lcmtypes_cpp DEPENDS ${hilrig_lcm_cpp_headers}
  SOURCES ${hilrig_lcm_files})

# Header-only: the generated headers, LCM itself, and the channel names. The generated headers
# are SYSTEM includes because they use C casts and implicit conversions that -Wold-style-cast
# and -Wconversion report in every consumer.
add_library(hilrig_lcmtypes INTERFACE)
add_library(hilrig::lcmtypes ALIAS hilrig_lcmtypes)
target_include_directories(hilrig_lcmtypes SYSTEM INTERFACE
  $<BUILD_INTERFACE:${hilrig_lcm_cpp_dir}>)
target_include_directories(hilrig_lcmtypes INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hilrig_lcmtypes INTERFACE PkgConfig::LCM)
target_compile_features(hilrig_lcmtypes INTERFACE cxx_std_17)
# LCM 1.3.1's lcm_coretypes.h encodes and decodes doubles through (int64_t *) casts of double
# arrays, which breaks strict aliasing: GCC 12 at -O2 decodes every double as 0 (seen in the
# core's LCM thread). Everything that includes the generated headers turns the rule off.
target_compile_options(hilrig_lcmtypes INTERFACE -fno-strict-aliasing)
# Consumers compile only after the headers exist (an INTERFACE library's dependencies are
# added to every target that links it).
add_dependencies(hilrig_lcmtypes hilrig_lcmtypes_cpp)

if(NOT HILRIG_LCM_JAVA)
  return()
endif()

find_package(Java 11 REQUIRED COMPONENTS Runtime Development)
include(UseJava)
pkg_get_variable(_lcm_java_classpath lcm-java classpath)
set(LCM_JAR "${_lcm_java_classpath}" CACHE FILEPATH "LCM's Java library (Debian: liblcm-java)")
if(NOT LCM_JAR OR NOT EXISTS "${LCM_JAR}")
  message(FATAL_ERROR "LCM_JAR: expected LCM's lcm.jar (Debian package liblcm-java; "
    "pkg-config lcm-java gives its path) (got '${LCM_JAR}')")
endif()

# The types for lcm-spy: build/lcmtypes/hilrig_lcmtypes.jar.
set(CMAKE_JAVA_COMPILE_FLAGS -encoding UTF-8 -nowarn)
add_jar(hilrig_lcmtypes_jar
  SOURCES ${hilrig_lcm_java_sources}
  INCLUDE_JARS ${LCM_JAR}
  OUTPUT_NAME hilrig_lcmtypes
  OUTPUT_DIR ${CMAKE_BINARY_DIR}/lcmtypes)

# build/lcmtypes/lcm-spy: lcm-spy with the types on its class path (see README.md). lcm-spy's
# charts need jchart2d (Debian: libjchart2d-java); without it lcm-spy still lists and decodes.
set(JCHART2D_JAR /usr/share/java/jchart2d.jar CACHE FILEPATH
  "jchart2d, used by lcm-spy's charts (Debian: libjchart2d-java)")
get_target_property(HILRIG_LCMTYPES_JAR hilrig_lcmtypes_jar JAR_FILE)
configure_file(lcm-spy.in ${CMAKE_BINARY_DIR}/lcmtypes/lcm-spy @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
  WORLD_READ WORLD_EXECUTE)

# Loads the jar the way lcm-spy does (lcm.spy.LCMTypeDatabase) and checks every type. It needs
# only lcm.jar to compile: the types are found on the class path at run time, by name.
set(CMAKE_JAVA_COMPILE_FLAGS -encoding UTF-8 -Xlint:all -Werror)
add_jar(hilrig_lcmtypes_check_jar
  SOURCES java/LcmTypesCheck.java
  INCLUDE_JARS ${LCM_JAR}
  OUTPUT_NAME hilrig_lcmtypes_check
  OUTPUT_DIR ${CMAKE_BINARY_DIR}/lcmtypes)
unset(CMAKE_JAVA_COMPILE_FLAGS)

if(HILRIG_BUILD_TESTS)
  get_target_property(_check_jar hilrig_lcmtypes_check_jar JAR_FILE)
  # -Djava.awt.headless: CI has no display (LCM's type scan loads lcm.spy's Swing classes).
  # CLASSPATH is unset because LCM's class scan also reads it.
  add_test(NAME lcmtypes_jar_loads_in_lcm_spy_database
    COMMAND ${CMAKE_COMMAND} -E env --unset=CLASSPATH
      ${Java_JAVA_EXECUTABLE} -Djava.awt.headless=true
      -cp "${LCM_JAR}:${HILRIG_LCMTYPES_JAR}:${_check_jar}"
      hilrig.check.LcmTypesCheck ${hilrig_lcm_types})
  set_tests_properties(lcmtypes_jar_loads_in_lcm_spy_database PROPERTIES LABELS unit
    TIMEOUT 60)
endif()

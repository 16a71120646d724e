# Runs fastddsgen on each IDL file of a comma-separated list, one after the other, and keeps only each
# file's own outputs (fastddsgen also regenerates
# every included IDL next to it; those copies are dropped, each IDL is generated once in its own
# package folder). -cs: identifiers are case-sensitive, as in ROS 2 messages (a field `header` of
# type Header in the same module, like geometry_msgs/PoseStamped's `pose`). Invoked by
# idl/CMakeLists.txt as
#   cmake -DFASTDDSGEN=... -DIDL_ROOT=... -DIDLS=pkg/msg/A.idl,pkg/msg/B.idl -DOUT_ROOT=... -P run_fastddsgen.cmake
# The files are generated serially: concurrent fastddsgen runs on IDLs of the same name
# (std_msgs/Header, cairn_msgs/Header) were seen to lose one run's output under make -j. The cause
# is fastddsgen's preprocessing into a fixed path, /tmp/<name>.idl.cc, which two build trees on one
# host share as well; `-t` moves it into each run's own temporary folder.
foreach(var FASTDDSGEN IDL_ROOT IDLS OUT_ROOT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fastddsgen.cmake: ${var} is not set")
  endif()
endforeach()
string(REPLACE "," ";" IDLS "${IDLS}")
foreach(IDL IN LISTS IDLS)
  get_filename_component(name "${IDL}" NAME_WE)
  get_filename_component(rel_dir "${IDL}" DIRECTORY)
  string(MAKE_C_IDENTIFIER "${IDL}" tag)
  set(tmp "${OUT_ROOT}/.tmp/${tag}")
  file(REMOVE_RECURSE "${tmp}")
  file(MAKE_DIRECTORY "${tmp}" "${OUT_ROOT}/${rel_dir}")
  execute_process(
    COMMAND "${FASTDDSGEN}" -typeros2 -cs -replace -t "${tmp}" -d "${tmp}" -I "${IDL_ROOT}" "${IDL}"
    WORKING_DIRECTORY "${IDL_ROOT}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fastddsgen failed on ${IDL} (${rc}):\n${out}\n${err}")
  endif()
  foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
    if(NOT EXISTS "${tmp}/${name}${suffix}")
      message(FATAL_ERROR "fastddsgen did not write ${name}${suffix} for ${IDL}:\n${out}\n${err}")
    endif()
    file(COPY "${tmp}/${name}${suffix}" DESTINATION "${OUT_ROOT}/${rel_dir}")
  endforeach()
  file(REMOVE_RECURSE "${tmp}")
endforeach()

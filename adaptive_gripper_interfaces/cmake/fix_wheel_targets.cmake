# Injected with -DCMAKE_PROJECT_INCLUDE=... when building against the ROS 2 Jazzy PyPI wheels.
#
# The wheels' exported *__rosidl_generator_py targets carry the include directories of the machine
# that built them (/opt/python/cp311-cp311/... for Python and numpy). CMake refuses to generate
# with non-existent include paths, so once every target is known (a deferred call at the end of
# the top directory) the stale entries are replaced by this interpreter's Python and numpy
# include directories. A normal ROS install has no stale paths and nothing changes.

find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)

# The ament index must list every prefix that holds ROS packages, or no rosidl_typesupport_c is
# found. With the wheels those are the prefixes of the interpreter's site-packages folders: the
# venv itself, and pip's temporary build environment in an isolated build.
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c
    "import os, sys; print(';'.join(sorted({os.path.abspath(os.path.join(p, '..', '..', '..')) for p in sys.path if p.endswith('site-packages')} | {sys.prefix})))"
  OUTPUT_VARIABLE _python_prefixes
  OUTPUT_STRIP_TRAILING_WHITESPACE)
set(_ament_prefixes "$ENV{AMENT_PREFIX_PATH}")
string(REPLACE ":" ";" _ament_prefixes "${_ament_prefixes}")
foreach(_prefix IN LISTS _python_prefixes)
  if(EXISTS "${_prefix}/share/ament_index" AND NOT _prefix IN_LIST _ament_prefixes)
    list(APPEND _ament_prefixes "${_prefix}")
  endif()
endforeach()
list(REMOVE_ITEM _ament_prefixes "")
string(REPLACE ";" ":" _ament_prefixes "${_ament_prefixes}")
set(ENV{AMENT_PREFIX_PATH} "${_ament_prefixes}")

function(_adaptive_gripper_fix_wheel_targets)
  get_directory_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    if(NOT _target MATCHES "__rosidl_generator_py$")
      continue()
    endif()
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_fixed "")
    set(_changed FALSE)
    foreach(_dir IN LISTS _dirs)
      if(EXISTS "${_dir}" OR _dir MATCHES "^\\$<")
        list(APPEND _fixed "${_dir}")
      else()
        set(_changed TRUE)
      endif()
    endforeach()
    if(_changed)
      list(APPEND _fixed ${Python3_INCLUDE_DIRS} ${Python3_NumPy_INCLUDE_DIRS})
      list(REMOVE_DUPLICATES _fixed)
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fixed}")
    endif()
  endforeach()
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL _adaptive_gripper_fix_wheel_targets)

# Debian 12's OpenImageIO CMake package lists /usr/include/opencv4 among its include
# directories although libopenimageio-dev does not depend on OpenCV; CMake refuses
# non-existent include paths of imported targets. Drop the paths that do not exist.
find_package(OpenImageIO REQUIRED)
foreach(_ffraster_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_ffraster_oiio_target})
    get_target_property(_ffraster_dirs ${_ffraster_oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_ffraster_dirs)
      set(_ffraster_existing "")
      foreach(_ffraster_dir IN LISTS _ffraster_dirs)
        if(EXISTS "${_ffraster_dir}" OR _ffraster_dir MATCHES "^\\$<")
          list(APPEND _ffraster_existing "${_ffraster_dir}")
        endif()
      endforeach()
      set_target_properties(${_ffraster_oiio_target} PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${_ffraster_existing}")
    endif()
  endif()
endforeach()

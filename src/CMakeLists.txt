configure_file(${CMAKE_CURRENT_SOURCE_DIR}/BuildInfo.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/BuildInfo.cpp @ONLY)
file(GLOB TLSPH_LIBRARY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tlsph ${TLSPH_LIBRARY_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/BuildInfo.cpp)
add_library(tlsph::tlsph ALIAS tlsph)
target_include_directories(tlsph PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tlsph PUBLIC Kokkos::kokkos
  PRIVATE hdf5::hdf5 yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(tlsph PRIVATE ${TLSPH_WARNINGS})
if(TLSPH_HAVE_MPI)
  target_link_libraries(tlsph PUBLIC MPI::MPI_CXX)
  target_compile_definitions(tlsph PUBLIC TLSPH_HAVE_MPI)
endif()
if(TLSPH_DEVICE_SHAPED_HOST)
  target_compile_definitions(tlsph PUBLIC TLSPH_DEVICE_SHAPED_HOST)
endif()
set_target_properties(tlsph PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS tlsph EXPORT tlsphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

if(TLSPH_ENABLE_APP)
  file(GLOB TLSPH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  add_executable(tlsph_app ${TLSPH_APP_SOURCES})
  set_target_properties(tlsph_app PROPERTIES OUTPUT_NAME tlsph RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_libraries(tlsph_app PRIVATE tlsph fmt::fmt)
  target_compile_options(tlsph_app PRIVATE ${TLSPH_WARNINGS})
  install(TARGETS tlsph_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The simulator. Two libraries so that their parts build on their own:
#   heed_sim_humans  characters: glTF humanoid generator, assimp loading, skeletal animation,
#                    skinning, faces (no OpenGL)
#   heed_sim         OSMesa renderer, virtual stereo head, simulated pan/tilt, scenes, ground truth
# Never link libGL here (docs/notes.md): GL calls would silently go to libGL and images turn black.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(assimp REQUIRED)

file(GLOB HEED_SIM_HUMANS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/humans/*.cc)
if(HEED_SIM_HUMANS_SOURCES)
  add_library(heed_sim_humans ${HEED_SIM_HUMANS_SOURCES})
  target_include_directories(heed_sim_humans PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(heed_sim_humans PUBLIC heed_tracker opencv_imgcodecs
                        nlohmann_json::nlohmann_json PRIVATE assimp::assimp)
endif()

file(GLOB HEED_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(HEED_SIM_SOURCES)
  add_library(heed_sim ${HEED_SIM_SOURCES})
  # In a unity build the renderer compiles alone: its Impl holds types of its anonymous
  # namespace, which gcc warns about (-Wsubobject-linkage) once the file is included.
  set_source_files_properties(src/renderer.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  target_include_directories(heed_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(heed_sim PRIVATE GL_GLEXT_PROTOTYPES)
  # assimp reads static props (shapes.h LoadStaticModel); OSMesa renders. Both stay PRIVATE.
  # Threads: StereoHeadConfig.threads = 2 renders the right view on a worker thread.
  find_package(Threads REQUIRED)
  target_link_libraries(heed_sim PUBLIC heed_tracker opencv_imgcodecs
                        PRIVATE PkgConfig::OSMESA assimp::assimp Threads::Threads)
  if(TARGET heed_sim_humans)
    target_link_libraries(heed_sim PUBLIC heed_sim_humans)
    # world.h's MakeCharacterModel / AddPerson(Character) exist only with the humans library.
    target_compile_definitions(heed_sim PUBLIC HEED_SIM_HAVE_HUMANS=1)
  endif()
endif()

# The scenario compiler: a parsed scenario (scenes/) as a world, posed at time t, and as a
# camera port for the loop.
if(TARGET heed_sim AND TARGET heed_sim_humans)
  add_library(heed_sim_scenario scenario/src/scenario_world.cc)
  target_include_directories(heed_sim_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenario/include)
  target_link_libraries(heed_sim_scenario PUBLIC heed_sim heed_scenes heed_io)
endif()

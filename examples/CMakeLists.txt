# The polyp-cad command-line program: it composes the module's classes and holds no algorithm of
# its own.  VTK (for meshes, .vtp files and rendering) is used here and only here.

add_library(PolypCadCli STATIC
  polyp-cad/CommandLine.cxx
  polyp-cad/VolumeOptions.cxx
  polyp-cad/Progress.cxx
  polyp-cad/Interrupt.cxx
  polyp-cad/OutputOptions.cxx
  )
target_include_directories(PolypCadCli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/polyp-cad)
target_link_libraries(PolypCadCli PUBLIC LinesOfCurvatureCAD)
# The version recorded in the manifest of every result folder.
target_compile_definitions(PolypCadCli PRIVATE POLYP_CAD_VERSION="${LinesOfCurvature_VERSION}")

# The VTK bridge of the mesh path (paper 4.1): flying edges on a patch -> the module's triangle mesh.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore)
add_library(PolypCadMesh STATIC polyp-cad/MeshBridge.cxx)
target_include_directories(PolypCadMesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/polyp-cad)
target_link_libraries(PolypCadMesh PUBLIC LinesOfCurvature PRIVATE ${VTK_LIBRARIES})

add_executable(polyp-cad
  polyp-cad/main.cxx
  polyp-cad/CommandCurvature.cxx
  polyp-cad/CommandPhantom.cxx
  polyp-cad/CommandStreamlines.cxx
  polyp-cad/CommandCandidates.cxx
  polyp-cad/CommandDetect.cxx
  polyp-cad/CommandStudy.cxx
  polyp-cad/CommandCompare.cxx
  polyp-cad/CommandRender.cxx
  polyp-cad/CommandSrRead.cxx
  )
target_link_libraries(polyp-cad PRIVATE PolypCadCli LinesOfCurvatureCAD)
# The version written into the structured reports of detect --sr (Software Versions, Algorithm Version).
target_compile_definitions(polyp-cad PRIVATE POLYP_CAD_VERSION="${LinesOfCurvature_VERSION}")
target_link_libraries(polyp-cad PRIVATE PolypCadMesh)

# Renderings (render, detect --render, study figures): VTK through X (Debian's VTK 9.1 has no OSMesa or EGL).
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms FiltersCore FiltersGeneral
  FiltersSources IOImage IOXML RenderingCore RenderingOpenGL2 RenderingFreeType RenderingContext2D
  RenderingContextOpenGL2 ChartsCore ViewsContext2D InteractionStyle)
find_package(X11 REQUIRED)
add_library(PolypCadRender STATIC
  polyp-cad/RenderPatch.cxx
  polyp-cad/RenderDisplay.cxx
  polyp-cad/RenderReport.cxx
  )
target_link_libraries(PolypCadRender PUBLIC PolypCadCli LinesOfCurvatureCAD PRIVATE ${VTK_LIBRARIES} X11::X11)
vtk_module_autoinit(TARGETS PolypCadRender MODULES ${VTK_LIBRARIES})
target_link_libraries(polyp-cad PRIVATE PolypCadRender)
install(TARGETS polyp-cad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

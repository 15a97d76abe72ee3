# LinesOfCurvature as an ITK remote module: copy this file into ITK's Modules/Remote/ and configure ITK with
# -DModule_LinesOfCurvature=ON (test/itk-source/run.sh builds the module inside ITK from a link instead).
#
# Compliance, on ITK's scale of remote-module levels (0-5), evaluated 2026-12-22 by the module's maintainers:
# level 2.
#   1 (compiles on one platform) and 2 (builds for a set of environments, possibly with particular external
#     libraries): met on Linux with GCC 12 and Clang 14, against Debian's ITK 5.2 and inside ITK 5.4 built from
#     source.
#   3 (beta quality: a stable, complete interface; tests that pass; at least 10 % line coverage): the interface
#     and the tests are there (GoogleTest against analytic spheres, cylinders, tori and ellipsoids; command-line,
#     sanitizer and fuzzing runs), but the coverage has not been measured, so the level is not claimed.
#   4 (ITK's style, nothing beyond ITK's own requirements, every supported platform, 75 % coverage, CI): ITK's
#     style (its .clang-format, macros and naming) and continuous integration, yes; the CAD library needs DCMTK's
#     dcmsr and nlohmann/json (the curvature library needs ITK only), and Windows and macOS are untested.
#   5 (widely depended on, wrapped, above 90 % coverage): no; the Python wrapping (wrapping/) is not built yet.

# The module's repository: give its URL (and the commit) where it is published, for example with
#   -DLinesOfCurvature_GIT_REPOSITORY=https://host/group/ITKLinesOfCurvature.git, or a local clone's file:// URL.
set(LinesOfCurvature_GIT_REPOSITORY "" CACHE STRING "Git URL of the LinesOfCurvature remote module")
set(LinesOfCurvature_GIT_TAG "main" CACHE STRING "Commit or tag of the LinesOfCurvature remote module")
itk_fetch_module(
  LinesOfCurvature
  "Lines of curvature on iso-surfaces and triangle meshes, and computer-aided detection of colonic polyps in CT
colonography built on them (Zhao et al., IEEE TVCG 2006)."
  MODULE_COMPLIANCE_LEVEL 2
  GIT_REPOSITORY ${LinesOfCurvature_GIT_REPOSITORY}
  GIT_TAG ${LinesOfCurvature_GIT_TAG}
  )

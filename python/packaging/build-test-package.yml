# NOT RUNNABLE HERE -- GitHub Actions workflow of an ITK remote module, on ITK's reusable workflows
# (InsightSoftwareConsortium/ITKRemoteModuleBuildTestPackageAction): builds and tests the C++ module
# against an ITK build, then builds, tests (wrapping/test) and packages the Python wheels described by
# pyproject.toml on Linux, macOS and Windows.  To use it: copy to .github/workflows/ and pyproject.toml to
# the repository's top folder.  This project's own CI is .ci/run (the README's test command).
name: Build, test, package

on: [push, pull_request]

jobs:
  cxx-build-workflow:
    uses: InsightSoftwareConsortium/ITKRemoteModuleBuildTestPackageAction/.github/workflows/build-test-cxx.yml@v5.4.0
    with:
      # the module needs GDCM (DICOM) and the image-feature / smoothing groups, not the whole toolkit
      itk-cmake-options: '-DITK_BUILD_DEFAULT_MODULES:BOOL=OFF -DITKGroup_Core:BOOL=ON -DITKGroup_Filtering:BOOL=ON -DITKGroup_IO:BOOL=ON -DITKGroup_Segmentation:BOOL=ON'
      cmake-options: '-DLinesOfCurvature_BUILD_EXAMPLES:BOOL=OFF -DLinesOfCurvature_BUILD_PYTHON:BOOL=OFF'

  python-build-workflow:
    uses: InsightSoftwareConsortium/ITKRemoteModuleBuildTestPackageAction/.github/workflows/build-test-package-python.yml@v5.4.0
    with:
      cmake-options: '-DLinesOfCurvature_BUILD_EXAMPLES:BOOL=OFF -DLinesOfCurvature_BUILD_PYTHON:BOOL=OFF'
      test-notebooks: false
    secrets:
      pypi_password: ${{ secrets.pypi_password }}

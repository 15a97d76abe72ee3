itk_module_test()

# One GoogleTest driver for the module's C++ tests: few heavy translation units, one link.
set(LinesOfCurvatureGTests
  itkSurfaceCurvatureMathGTest.cxx
  itkPrincipalCurvatureImageFilterGTest.cxx
  itkIsoSurfaceEvaluatorGTest.cxx
  itkStreamlineFeaturesGTest.cxx
  itkJsonAndModelGTest.cxx
  itkPolypCadFilterGTest.cxx
  )
CreateGoogleTestDriver(LinesOfCurvature "${LinesOfCurvature-Test_LIBRARIES}" "${LinesOfCurvatureGTests};itkTestImageIOFactories.cxx")

# Lumen segmentation and polyp candidate pre-detection: its own driver.
set(LinesOfCurvatureCandidatesGTests itkPolypCandidateGTest.cxx itkElectronicCleansingGTest.cxx)
CreateGoogleTestDriver(LinesOfCurvatureCandidates "${LinesOfCurvature-Test_LIBRARIES}" "${LinesOfCurvatureCandidatesGTests};itkTestImageIOFactories.cxx")
# Candidate evaluation on the phantoms of seeds 1-10 (sensitivity, false candidates per scan): run by hand.
add_executable(itkCandidateEvaluation itkCandidateEvaluation.cxx)
target_link_libraries(itkCandidateEvaluation ${LinesOfCurvature-Test_LIBRARIES})

# Lines of curvature on iso-surfaces (paper 4.2.2-4.2.3): its own driver.
set(LinesOfCurvatureStreamlinesGTests itkCurvatureStreamlineGTest.cxx)
CreateGoogleTestDriver(LinesOfCurvatureStreamlines "${LinesOfCurvature-Test_LIBRARIES}" "${LinesOfCurvatureStreamlinesGTests};itkTestImageIOFactories.cxx")

# The colon phantom and DICOM in / out: their own driver (dump2dcm writes the foreign series).
set(LinesOfCurvaturePhantomGTests itkColonPhantomGTest.cxx itkDicomIOGTest.cxx)
CreateGoogleTestDriver(LinesOfCurvaturePhantom "${LinesOfCurvature-Test_LIBRARIES}" "${LinesOfCurvaturePhantomGTests};itkTestImageIOFactories.cxx")
find_program(LOC_DUMP2DCM dump2dcm)
target_compile_definitions(LinesOfCurvaturePhantomGTestDriver PRIVATE
  LOC_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}" LOC_DUMP2DCM="${LOC_DUMP2DCM}")
# itkDicomIOGTest.cxx writes odd files with GDCM itself: its libraries are named (an ITK source tree with the
# system's GDCM does not pass them on through ITKIOGDCM).
target_link_libraries(LinesOfCurvaturePhantomGTestDriver ${ITKGDCM_LIBRARIES})
add_executable(itkColonPhantomBenchmark itkColonPhantomBenchmark.cxx)
target_link_libraries(itkColonPhantomBenchmark ${LinesOfCurvature-Test_LIBRARIES})
if(TARGET polyp-cad)
  itk_add_test(NAME polypCadPhantomCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/phantom.sh $<TARGET_FILE:polyp-cad> ${CMAKE_CURRENT_BINARY_DIR}/cli-phantom)
endif()

# Renderings (issue 7): polyp-cad render on a phantom patch, headless (a private Xvfb), image checked.
if(TARGET polyp-cad)
  itk_add_test(NAME polypCadRenderCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/render.sh $<TARGET_FILE:polyp-cad> ${CMAKE_CURRENT_BINARY_DIR}/cli-render)
endif()

# Benchmark programs: built with the tests, run by hand (they measure, they do not assert).
add_executable(itkPrincipalCurvatureBenchmark itkPrincipalCurvatureBenchmark.cxx)
target_link_libraries(itkPrincipalCurvatureBenchmark ${LinesOfCurvature-Test_LIBRARIES})
add_executable(itkElectronicCleansingBenchmark itkElectronicCleansingBenchmark.cxx)
target_link_libraries(itkElectronicCleansingBenchmark ${LinesOfCurvature-Test_LIBRARIES})
add_executable(itkStreamlineBenchmark itkStreamlineBenchmark.cxx)
target_link_libraries(itkStreamlineBenchmark ${LinesOfCurvature-Test_LIBRARIES})

# Command-line tests: small volumes written at test time, the program run as a user would.
add_executable(itkMakeTestVolume itkMakeTestVolume.cxx)
target_link_libraries(itkMakeTestVolume ${LinesOfCurvature-Test_LIBRARIES})
add_executable(itkMakeObliqueSeries itkMakeObliqueSeries.cxx)
target_link_libraries(itkMakeObliqueSeries ${LinesOfCurvature-Test_LIBRARIES})
if(TARGET polyp-cad)
  # detect --sr, sr-read and the reports' validation (dsrdump, dciodvfy, pydicom).
  itk_add_test(NAME polypCadStructuredReportCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sr.sh $<TARGET_FILE:polyp-cad>
      $<TARGET_FILE:itkMakeObliqueSeries> ${CMAKE_CURRENT_BINARY_DIR}/cli-sr)
  # The PACS loop with a real Orthanc (examples/orthanc/), when Orthanc and DCMTK's storescu are installed.
  find_program(LOC_ORTHANC Orthanc PATHS /usr/sbin)
  find_program(LOC_STORESCU storescu)
  if(LOC_ORTHANC AND LOC_STORESCU)
    itk_add_test(NAME polypCadOrthancCli
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/orthanc.sh $<TARGET_FILE:polyp-cad>
        $<TARGET_FILE:itkMakeObliqueSeries> ${CMAKE_CURRENT_BINARY_DIR}/cli-orthanc)
    # The test holds itself to two minutes (test/cli/orthanc.sh); this is only the hard stop.
    set_tests_properties(polypCadOrthancCli PROPERTIES TIMEOUT 300)
  endif()
endif()
if(TARGET polyp-cad)
  # Electronic cleansing of tagged fluid and stool (detect, candidates, phantom --stratum fluid --dry).
  itk_add_test(NAME polypCadCleansingCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cleansing.sh $<TARGET_FILE:polyp-cad> ${CMAKE_CURRENT_BINARY_DIR}/cli-cleansing)
endif()
if(TARGET polyp-cad)
  itk_add_test(NAME polypCadCurvatureCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/curvature.sh $<TARGET_FILE:polyp-cad>
      $<TARGET_FILE:itkMakeTestVolume> ${CMAKE_CURRENT_BINARY_DIR}/cli-curvature)
  itk_add_test(NAME polypCadStreamlinesCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/streamlines.sh $<TARGET_FILE:polyp-cad>
      $<TARGET_FILE:itkMakeTestVolume> ${CMAKE_CURRENT_BINARY_DIR}/cli-streamlines)
  itk_add_test(NAME polypCadCandidatesCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/candidates.sh $<TARGET_FILE:polyp-cad>
      $<TARGET_FILE:itkMakeTestVolume> ${CMAKE_CURRENT_BINARY_DIR}/cli-candidates)
  itk_add_test(NAME polypCadDetectCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/detect.sh $<TARGET_FILE:polyp-cad>
      $<TARGET_FILE:itkMakeTestVolume> ${CMAKE_CURRENT_BINARY_DIR}/cli-detect)
  # Doubtful inputs (NaN, too thin, no rescale, all air, all tissue, metal) refused or warned about on one line.
  itk_add_test(NAME polypCadInputChecksCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/input-checks.sh $<TARGET_FILE:polyp-cad>
      $<TARGET_FILE:itkMakeTestVolume> ${CMAKE_CURRENT_BINARY_DIR}/cli-input-checks)
  # The lumen on a coronal scan whose rectal catheter's channel joins the colon to the outside air.
  itk_add_test(NAME polypCadLumenCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/lumen.sh $<TARGET_FILE:polyp-cad> ${CMAKE_CURRENT_BINARY_DIR}/cli-lumen)
  # The output policy: no output over an input, manifests, foreign files kept, stale temporaries removed.
  itk_add_test(NAME polypCadOutputPolicyCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/output-policy.sh $<TARGET_FILE:polyp-cad>
      ${CMAKE_CURRENT_BINARY_DIR}/cli-output-policy)
  # Training on annotated cases: annotations.csv / annotations.json in place of truth.json; bad annotation files.
  itk_add_test(NAME polypCadAnnotationsCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/annotations.sh $<TARGET_FILE:polyp-cad>
      ${CMAKE_CURRENT_BINARY_DIR}/cli-annotations)
  # Out-of-distribution evaluation: held-out strata, the trained model's provenance and operating points.
  itk_add_test(NAME polypCadOutOfDistributionCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ood.sh $<TARGET_FILE:polyp-cad> ${CMAKE_CURRENT_BINARY_DIR}/cli-ood)
  # The Snakemake cohort workflow (workflow/): a phantom cohort end to end, one study deleted and made again, a dry
  # run against the Slurm profile, a corrupt and a missing study, bad cohort sheets.
  find_program(LOC_SNAKEMAKE snakemake)
  if(LOC_SNAKEMAKE)
    itk_add_test(NAME polypCadWorkflowCli
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/workflow.sh $<TARGET_FILE:polyp-cad>
        ${CMAKE_CURRENT_BINARY_DIR}/cli-workflow)
  else()
    message(WARNING "snakemake not found: the cohort workflow's test is left out (bash examples/install-dependencies.sh)")
  endif()
endif()

# The mesh path (paper 4.1): triangle mesh, NVV curvature, mesh-constrained lines; the VTK bridge
# (examples/polyp-cad/MeshBridge.cxx) extracts the test meshes.
if(TARGET PolypCadMesh)
  set(LinesOfCurvatureMeshGTests itkMeshCurvatureGTest.cxx)
  CreateGoogleTestDriver(LinesOfCurvatureMesh "${LinesOfCurvature-Test_LIBRARIES};PolypCadMesh" "${LinesOfCurvatureMeshGTests};itkTestImageIOFactories.cxx")
  if(TARGET polyp-cad)
    itk_add_test(NAME polypCadMeshCli
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh.sh $<TARGET_FILE:polyp-cad>
        $<TARGET_FILE:itkMakeTestVolume> ${CMAKE_CURRENT_BINARY_DIR}/cli-mesh)
  endif()
  # Run by hand: NVV beside CGAL's jet fitting on the same torus mesh; the cohort summary of compare runs.
  find_package(CGAL QUIET)
  find_package(Eigen3 QUIET NO_MODULE)
  if(CGAL_FOUND AND TARGET Eigen3::Eigen)
    # CGAL (with the system Eigen) in a library of its own: ITK's own Eigen must not meet it in one file.
    add_library(itkMeshJetFitting STATIC itkMeshJetFitting.cxx)
    target_link_libraries(itkMeshJetFitting PRIVATE CGAL::CGAL Eigen3::Eigen)
    target_compile_definitions(itkMeshJetFitting PRIVATE CGAL_EIGEN3_ENABLED)
    add_executable(itkMeshCurvatureBenchmark itkMeshCurvatureBenchmark.cxx)
    target_link_libraries(itkMeshCurvatureBenchmark ${LinesOfCurvature-Test_LIBRARIES} PolypCadMesh itkMeshJetFitting)
  endif()
  add_executable(itkMeshCohortComparison itkMeshCohortComparison.cxx)
  target_link_libraries(itkMeshCohortComparison ${LinesOfCurvature-Test_LIBRARIES})
endif()

# The files ITK's module machinery reads (itk-module.cmake, LinesOfCurvature.remote.cmake) as ITK reads them; the
# builds inside ITK 5.4 from source are test/itk-source/run.sh, run by hand (README, "Inside ITK built from source").
itk_add_test(NAME itkModuleFilesCheck
  COMMAND ${CMAKE_COMMAND} -DTOP=${LinesOfCurvature_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/itk-source/check-module-files.cmake)

# Fuzz harnesses replayed on committed inputs; the libFuzzer programs with LinesOfCurvature_BUILD_FUZZERS.
add_subdirectory(fuzz)

# Hardening (issue 9): odd real-world DICOM files (python3-pydicom's test files) alone and mixed into a
# series; polyp-cad detect interrupted mid-run, 1 vs 2 threads on a default-size phantom, --max-memory.
add_executable(itkDicomCorpusTest itkDicomCorpusTest.cxx)
target_link_libraries(itkDicomCorpusTest ${LinesOfCurvature-Test_LIBRARIES})
find_path(LOC_PYDICOM_TEST_FILES CT_small.dcm PATHS /usr/lib/python3/dist-packages/pydicom/data/test_files
  NO_DEFAULT_PATH)
if(LOC_PYDICOM_TEST_FILES)
  itk_add_test(NAME dicomOddFilesCorpus
    COMMAND itkDicomCorpusTest ${LOC_PYDICOM_TEST_FILES} ${CMAKE_CURRENT_BINARY_DIR}/dicom-corpus)
endif()
if(TARGET polyp-cad)
  itk_add_test(NAME polypCadInterruptCli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt.sh $<TARGET_FILE:polyp-cad> ${CMAKE_CURRENT_BINARY_DIR}/cli-interrupt)
endif()
set(LinesOfCurvatureHardeningGTests itkHardeningGTest.cxx)
CreateGoogleTestDriver(LinesOfCurvatureHardening "${LinesOfCurvature-Test_LIBRARIES}" "${LinesOfCurvatureHardeningGTests};itkTestImageIOFactories.cxx")

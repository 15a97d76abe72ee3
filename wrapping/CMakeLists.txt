# ITK Python wrapping of the module (used when the module is built inside an ITK build with
# ITK_WRAP_PYTHON on; Debian's ITK has no wrapping, so these files cannot be exercised here).
itk_wrap_module(LinesOfCurvature)
itk_auto_load_submodules()
itk_end_wrap_module()

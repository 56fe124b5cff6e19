# `import punchline` (python/punchline_module.cpp): a pybind11 extension module over libpunchline,
# built into build/python/ (PYTHONPATH=build/python) and installed into the interpreter's
# platform-specific site-packages by `meson install`.
python_module_py = import('python').find_installation(modules : ['numpy'])
pybind11 = dependency('pybind11')
python_module_py.extension_module('punchline', files('punchline_module.cpp'),
  dependencies : [punchline_dep, pybind11, python_module_py.dependency()],
  install : true)

# The extension links libjdt statically, so the package carries the library
# (build tree and wheel alike).  The .py files are copied beside it so that
# PYTHONPATH=<build>/bindings/python imports the built package.
jdt_ext = py.extension_module('_jdt_cffi', cffi_c,
  include_directories: inc,
  link_with: libjdt.get_static_lib(),
  dependencies: [py_dep, omp_dep, m_dep],
  override_options: ['warning_level=0'],
  install: true,
  install_tag: 'python-runtime',
  subdir: 'jdt')

jdt_py_sources = ['__init__.py', '_arrays.py', 'errors.py', 'model.py', 'policy.py',
                  'figures.py', 'py.typed']
foreach f : jdt_py_sources
  configure_file(input: f, output: f, copy: true)
endforeach
py.install_sources(jdt_py_sources, subdir: 'jdt')

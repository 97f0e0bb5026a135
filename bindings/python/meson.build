# cffi API mode: build_ffi.py emits the C source of jdt._jdt_cffi from the
# cdef; the compiler checks the cdef against include/jdt.h.
cffi_c = custom_target('jdt-cffi-source',
  input: files('build_ffi.py', 'jdt_cdef.h'),
  output: '_jdt_cffi.c',
  command: [py, '@INPUT0@', '@INPUT1@', '@OUTPUT@'])

subdir('jdt')

if py.found() and run_command(py, '-c', 'import pytest, numpy', check: false).returncode() == 0
  test('python', py,
    args: ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', meson.current_source_dir() / 'tests'],
    env: {
      'PYTHONPATH': meson.current_build_dir(),
      'JDT_TRACE': jdt_trace_exe.full_path(),
      'JDT_SOLVE': jdt_solve_exe.full_path(),
      'MPLBACKEND': 'Agg',
    },
    depends: [jdt_ext, jdt_trace_exe, jdt_solve_exe],
    suite: 'python',
    timeout: 600)
endif

jdt_sources = files(
  'status.c',
  'arm.c',
  'path.c',
  'task.c',
  'problem.c',
  'lookup.c',
  'dp.c',
  'crc32c.c',
  'policy.c',
  'trace.c',
)

jdt_c_args = ['-DJDT_BUILDING'] + cc.get_supported_arguments('-ffp-contract=off')
if omp_dep.found()
  jdt_c_args += '-DJDT_HAVE_OPENMP'
endif

libjdt = both_libraries('jdt', jdt_sources,
  include_directories: inc,
  c_args: jdt_c_args,
  dependencies: [m_dep, omp_dep],
  gnu_symbol_visibility: 'hidden',
  version: meson.project_version(),
  soversion: '0',
  install: true)

libjdt_dep = declare_dependency(
  link_with: libjdt.get_shared_lib(),
  include_directories: inc,
  dependencies: m_dep)

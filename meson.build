project('libjdt', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.1',
  default_options: [
    'c_std=c99',
    'warning_level=3',
    'buildtype=release',
    'default_library=both',
  ])

cc = meson.get_compiler('c')
m_dep = cc.find_library('m', required: false)
omp_dep = dependency('openmp', required: get_option('openmp'))

inc = include_directories('include')
install_headers('include/jdt.h')

subdir('libjdt')
subdir('tools')

pymod = import('python')
py = pymod.find_installation(required: get_option('python'), modules: ['cffi'],
                              pure: false)
py_dep = py.found() ? py.dependency(required: get_option('python')) : disabler()
if py.found() and py_dep.found()
  subdir('bindings/python')
endif

check_dep = dependency('check', required: get_option('tests'))
if check_dep.found()
  subdir('tests')
endif

# meson test --setup=sanitize: for a build configured with
# -Db_sanitize=address,undefined; any report fails the test.
add_test_setup('sanitize',
  env: ['ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1',
        'UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1'],
  timeout_multiplier: 3)

valgrind = find_program('valgrind', required: false)
if valgrind.found()
  add_test_setup('valgrind',
    exe_wrapper: [valgrind, '--leak-check=full', '--error-exitcode=3',
                  '--errors-for-leak-kinds=definite'],
    env: ['CK_FORK=no', 'JDT_TEST_QUICK=1'],
    timeout_multiplier: 20)
endif

pkg = import('pkgconfig')
pkg.generate(libjdt,
  name: 'libjdt',
  description: 'Minimum joint-disturbance-torque motion planning for a 3R planar arm')

summary({'openmp': omp_dep.found(), 'tests': check_dep.found(),
         'python': py.found() and py_dep.found()})

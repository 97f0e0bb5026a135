jdt_sources = files(
  'status.c',
  'arm.c',
  'path.c',
  'task.c',
  'problem.c',
  'lookup.c',
  'dp.c',
  'kernel.c',
  'kernel_avx512.c',
  'kernel_avx2.c',
  'kernel_avx512sg.c',
  'runs.c',
  'crc32c.c',
  'policy.c',
  'trace.c',
)

jdt_c_args = ['-DJDT_BUILDING'] + cc.get_supported_arguments('-ffp-contract=off')
if omp_dep.found()
  jdt_c_args += '-DJDT_HAVE_OPENMP'
endif
# Runtime dispatch of the inner loops (AVX-512 / AVX2 / baseline) where
# the compiler and loader support function multi-versioning; portable C
# otherwise.
if get_option('simd').allowed() and host_machine.cpu_family() == 'x86_64'
  have_clones = cc.links('''
    __attribute__((target_clones("avx512f", "avx2", "default")))
    double f(const double *x, int n) { double s = 0; for (int i = 0; i < n; i++) s += x[i]; return s; }
    int main(void) { double x[4] = {1, 2, 3, 4}; return f(x, 4) == 10 ? 0 : 1; }
    ''', name: 'target_clones (runtime SIMD dispatch)')
  have_avx512 = cc.compiles('''
    #include <immintrin.h>
    __attribute__((target("avx512f,avx512dq,avx2")))
    double f(const double *v, __m512d x) {
      return _mm512_reduce_min_pd(_mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xff,
                                                           _mm512_cvttpd_epi64(x), v, 8));
    }
    int g(void) { __builtin_cpu_init(); return __builtin_cpu_supports("avx512dq"); }
    ''', name: 'AVX-512 intrinsics with the target attribute')
  if have_avx512
    jdt_c_args += '-DJDT_HAVE_AVX512_KERNEL'
  endif
  # kernel_avx512.c's kernels again on AVX2 and FMA (kernel_avx2.c)
  have_avx2 = cc.compiles('''
    #include <immintrin.h>
    __attribute__((target("avx2,fma")))
    double f(const double *v, __m256d x, __m256d m, __mmask8 k, __mmask16 w) {
      if ((k & _MM_CMPINT_LE) != (w & _MM_CMPINT_NLE))
        return 0.0;
      __m256d g = _mm256_mask_i64gather_pd(_mm256_setzero_pd(), v,
                                           _mm256_cvtepi32_epi64(_mm256_cvttpd_epi32(x)), m, 8);
      return _mm256_cvtsd_f64(_mm256_fnmadd_pd(g, x, _mm256_round_pd(x, 0x0b)));
    }
    int g(void) { __builtin_cpu_init(); return __builtin_cpu_supports("fma"); }
    ''', name: 'AVX2 and FMA intrinsics with the target attribute')
  if have_avx2
    jdt_c_args += '-DJDT_HAVE_AVX2_KERNEL'
  endif
  if have_avx512 or have_avx2
    if get_option('kernel_profile')
      jdt_c_args += '-DJDT_KERN_PROFILE'
    endif
  endif
  if cc.compiles('''
    #include <nmmintrin.h>
    __attribute__((target("sse4.2")))
    unsigned f(unsigned c, unsigned long long v) { return (unsigned)_mm_crc32_u64(c, v); }
    int g(void) { return __builtin_cpu_supports("sse4.2"); }
    ''', name: 'SSE4.2 CRC32 with the target attribute')
    jdt_c_args += '-DJDT_HAVE_SSE42_CRC'
  endif
  if have_clones
    jdt_c_args += '-DJDT_HAVE_TARGET_CLONES'
  elif get_option('simd').enabled()
    error('simd=enabled but the compiler cannot build target_clones')
  endif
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

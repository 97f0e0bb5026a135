/* crc32c.c - CRC-32C (Castagnoli): the SSE4.2 instruction on x86-64 CPUs
 * that have it (chosen at run time), portable slicing-by-8 elsewhere.
 * Both compute the same function (test-kernel compares them on random
 * buffers, lengths and alignments, and checks the standard test value). */
#include "internal.h"

#include <string.h>

#include "crc32c_table.h"

#if defined(JDT_HAVE_SSE42_CRC)
#include <nmmintrin.h>

__attribute__((target("sse4.2"))) static uint32_t crc32c_hw(uint32_t crc,
                                                            const void *buf,
                                                            size_t len)
{
    const unsigned char *p = (const unsigned char *)buf;
    uint64_t c = ~crc;
    while (len && ((uintptr_t)p & 7u)) {
        c = _mm_crc32_u8((uint32_t)c, *p++);
        len--;
    }
    while (len >= 8) {
        uint64_t v;
        memcpy(&v, p, 8); /* x86 is little-endian: memory order */
        c = _mm_crc32_u64(c, v);
        p += 8;
        len -= 8;
    }
    while (len--)
        c = _mm_crc32_u8((uint32_t)c, *p++);
    return ~(uint32_t)c;
}
#endif

uint32_t crc32c(uint32_t crc, const void *buf, size_t len)
{
#if defined(JDT_HAVE_SSE42_CRC)
    if (__builtin_cpu_supports("sse4.2"))
        return crc32c_hw(crc, buf, len);
#endif
    return crc32c_portable(crc, buf, len);
}

uint32_t crc32c_portable(uint32_t crc, const void *buf, size_t len)
{
    const unsigned char *p = (const unsigned char *)buf;
    crc = ~crc;
    while (len && ((uintptr_t)p & 7u)) {
        crc = crc32c_tab[0][(crc ^ *p++) & 0xffu] ^ (crc >> 8);
        len--;
    }
    while (len >= 8) {
        /* bytes in memory order, independent of host byte order */
        const uint32_t lo = crc ^ ((uint32_t)p[0] | (uint32_t)p[1] << 8 |
                                   (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24);
        const uint32_t hi = (uint32_t)p[4] | (uint32_t)p[5] << 8 |
                            (uint32_t)p[6] << 16 | (uint32_t)p[7] << 24;
        crc = crc32c_tab[7][lo & 0xffu] ^ crc32c_tab[6][(lo >> 8) & 0xffu] ^
              crc32c_tab[5][(lo >> 16) & 0xffu] ^ crc32c_tab[4][lo >> 24] ^
              crc32c_tab[3][hi & 0xffu] ^ crc32c_tab[2][(hi >> 8) & 0xffu] ^
              crc32c_tab[1][(hi >> 16) & 0xffu] ^ crc32c_tab[0][hi >> 24];
        p += 8;
        len -= 8;
    }
    while (len--)
        crc = crc32c_tab[0][(crc ^ *p++) & 0xffu] ^ (crc >> 8);
    return ~crc;
}

/* crc32c.c - CRC-32C (Castagnoli): the SSE4.2 instruction on x86-64 CPUs
 * that have it (chosen at run time; large buffers in three interleaved
 * chains, combined), portable slicing-by-8 elsewhere.
 * Both compute the same function (test-kernel compares them on random
 * buffers, lengths and alignments, and checks the standard test value). */
#include "internal.h"

#include <string.h>

#include "crc32c_table.h"

#if defined(JDT_HAVE_SSE42_CRC)
#include <nmmintrin.h>

/* a b mod the CRC-32C polynomial, bit-reflected (bit 31 is x^0) */
static uint32_t crc32c_mulmod(uint32_t a, uint32_t b)
{
    uint32_t m = 1u << 31, p = 0;
    for (;;) {
        if (a & m) {
            p ^= b;
            if ((a & (m - 1)) == 0)
                break;
        }
        m >>= 1;
        b = b & 1 ? (b >> 1) ^ 0x82f63b78u : b >> 1;
    }
    return p;
}

/* x^(8 n) mod the polynomial: the operator that moves a CRC register
 * over n zero bytes */
static uint32_t crc32c_x8n(size_t n)
{
    uint32_t p = 1u << 31, x = 1u << 23; /* x^0; x^8 */
    while (n) {
        if (n & 1)
            p = crc32c_mulmod(x, p);
        x = crc32c_mulmod(x, x);
        n >>= 1;
    }
    return p;
}

/* Buffers of at least this many bytes run three independent crc32
 * chains over thirds and combine them: the instruction's latency is three
 * times its throughput. */
#define CRC32C_SPLIT 4096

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
    if (len >= CRC32C_SPLIT) {
        /* the register is linear: reg(A B) = reg(A) moved over |B| zero
         * bytes, xor reg(B) from 0 */
        const size_t third = len / 24 * 8, n = third / 8;
        const unsigned char *q1 = p + third, *q2 = p + 2 * third;
        uint64_t c1 = 0, c2 = 0;
        size_t k;
        for (k = 0; k < n; k++) {
            uint64_t v0, v1, v2;
            memcpy(&v0, p + 8 * k, 8);
            memcpy(&v1, q1 + 8 * k, 8);
            memcpy(&v2, q2 + 8 * k, 8);
            c = _mm_crc32_u64(c, v0);
            c1 = _mm_crc32_u64(c1, v1);
            c2 = _mm_crc32_u64(c2, v2);
        }
        {
            const uint32_t op = crc32c_x8n(third);
            c = crc32c_mulmod(op, crc32c_mulmod(op, (uint32_t)c) ^ (uint32_t)c1) ^
                (uint32_t)c2;
        }
        p += 3 * third;
        len -= 3 * third;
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

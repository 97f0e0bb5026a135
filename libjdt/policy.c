/*
 * policy.c - the policy file: writing (crash-safe) and opening (validated).
 *
 * Layout (all integers and doubles in the writer's byte order, which the
 * endianness probe records; see README "Policy file format"):
 *
 *   [0, 4096)            header, CRC-32C of bytes [0, 4092) at 4092
 *   [4096, +S*N*2)       payload: int16 control index, [stage][theta3][dtheta3]
 *   [align 4096, +S*8)   stage-0 cost-to-go, double [theta3][dtheta3]
 *   [then, +N*4)         CRC-32C of each stage slab
 *   S = n_theta3 * n_dtheta3 nodes, N = stages.
 *
 * Invariants: a file at the target path is always complete.  The writer
 * fills a temporary file in the same directory whose header says 0
 * completed stages, reserves its full size first, and only after the last
 * slab, the cost table and the CRC table are written does it write the
 * final header, fsync, rename over the target and fsync the directory.
 */
#define _POSIX_C_SOURCE 200809L
#define _FILE_OFFSET_BITS 64
#include "internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define PF_MAGIC "\x89JDT\r\n\x1a\n"
#define PF_MAJOR 1
#define PF_MINOR 0
#define PF_PROBE 0x01020304u
#define PF_HEADER 4096u
#define PF_CRC_AT (PF_HEADER - 4u)

typedef struct pf_layout {
    uint64_t nodes, slab_bytes, payload_off, payload_bytes, cost0_off,
        crc_off, file_size;
} pf_layout;

static uint64_t align_up(uint64_t x, uint64_t a) { return (x + a - 1) / a * a; }

static void layout_of(const jdt_grid *g, pf_layout *L)
{
    L->nodes = (uint64_t)g->theta3.n * (uint64_t)g->dtheta3.n;
    L->slab_bytes = L->nodes * 2u;
    L->payload_off = PF_HEADER;
    L->payload_bytes = L->slab_bytes * (uint64_t)g->stages;
    L->cost0_off = align_up(L->payload_off + L->payload_bytes, 4096);
    L->crc_off = L->cost0_off + L->nodes * 8u;
    L->file_size = L->crc_off + 4u * (uint64_t)g->stages;
}

/* ---- header (de)serialisation at fixed offsets ---- */

typedef struct hdr_buf {
    unsigned char b[PF_HEADER];
    size_t at;
} hdr_buf;

static void put(hdr_buf *h, const void *v, size_t n)
{
    memcpy(h->b + h->at, v, n);
    h->at += n;
}
static void put_u16(hdr_buf *h, uint16_t v) { put(h, &v, 2); }
static void put_u32(hdr_buf *h, uint32_t v) { put(h, &v, 4); }
static void put_i32(hdr_buf *h, int32_t v) { put(h, &v, 4); }
static void put_u64(hdr_buf *h, uint64_t v) { put(h, &v, 8); }
static void put_f64(hdr_buf *h, double v) { put(h, &v, 8); }

static void get(hdr_buf *h, void *v, size_t n)
{
    memcpy(v, h->b + h->at, n);
    h->at += n;
}
static uint16_t get_u16(hdr_buf *h) { uint16_t v; get(h, &v, 2); return v; }
static uint32_t get_u32(hdr_buf *h) { uint32_t v; get(h, &v, 4); return v; }
static int32_t get_i32(hdr_buf *h) { int32_t v; get(h, &v, 4); return v; }
static uint64_t get_u64(hdr_buf *h) { uint64_t v; get(h, &v, 8); return v; }
static double get_f64(hdr_buf *h) { double v; get(h, &v, 8); return v; }

typedef struct pf_meta {
    jdt_problem p;
    int32_t completed;
    pf_layout L;
    double cost_start;
    uint32_t crc_table_crc, cost0_crc;
} pf_meta;

static void put_axis(hdr_buf *h, const jdt_axis *a)
{
    put_f64(h, a->min);
    put_f64(h, a->max);
}

static void header_encode(const pf_meta *m, hdr_buf *h)
{
    const jdt_problem *p = &m->p;
    int i;
    memset(h, 0, sizeof *h);
    put(h, PF_MAGIC, 8);
    put_u16(h, PF_MAJOR);
    put_u16(h, PF_MINOR);
    put_u32(h, PF_PROBE);
    put_u16(h, 2);  /* control element size */
    put_u16(h, 8);  /* cost element size */
    put_u32(h, PF_HEADER);
    put_i32(h, p->grid.theta3.n);
    put_i32(h, p->grid.dtheta3.n);
    put_i32(h, p->grid.tau3.n);
    put_i32(h, p->grid.stages);
    put_axis(h, &p->grid.theta3);
    put_axis(h, &p->grid.dtheta3);
    put_axis(h, &p->grid.tau3);
    for (i = 0; i < 3; i++)
        put_f64(h, p->robot.length[i]);
    for (i = 0; i < 3; i++)
        put_f64(h, p->robot.mass[i]);
    put_f64(h, p->path.start[0]);
    put_f64(h, p->path.start[1]);
    put_f64(h, p->path.end[0]);
    put_f64(h, p->path.end[1]);
    put_f64(h, p->path.duration);
    put_i32(h, p->path.profile);
    put_i32(h, p->criterion);
    put_i32(h, p->interp);
    put_i32(h, p->elbow);
    put_f64(h, p->start_theta3);
    put_f64(h, p->start_dtheta3);
    put_f64(h, p->sing_min);
    put_f64(h, p->a1_min);
    put_f64(h, p->terminal_tol);
    put_i32(h, m->completed);
    put_u32(h, 0); /* flags */
    put_u64(h, m->L.payload_off);
    put_u64(h, m->L.payload_bytes);
    put_u64(h, m->L.cost0_off);
    put_u64(h, m->L.crc_off);
    put_u64(h, m->L.file_size);
    put_f64(h, m->cost_start);
    put_u32(h, m->crc_table_crc);
    put_u32(h, m->cost0_crc);
    h->at = PF_CRC_AT;
    put_u32(h, crc32c(0, h->b, PF_CRC_AT));
}

static void get_axis(hdr_buf *h, jdt_axis *a)
{
    a->min = get_f64(h);
    a->max = get_f64(h);
}

/* Decode and validate; every failed check has its own status. */
static int header_decode(hdr_buf *h, uint64_t file_len, pf_meta *m,
                         jdt_error *err)
{
    jdt_problem *p = &m->p;
    uint16_t major, esz, csz;
    uint32_t probe, hsize, crc;
    uint64_t payload_off, payload_bytes, cost0_off, crc_off, file_size;
    int i, rc;
    jdt_error e;

    memset(m, 0, sizeof *m);
    if (file_len < PF_HEADER || memcmp(h->b, PF_MAGIC, 8) != 0)
        return err_set(err, JDT_E_NOT_POLICY,
                       "not a libjdt policy file (%s)",
                       file_len < PF_HEADER ? "shorter than a header"
                                            : "bad magic");
    h->at = 8;
    major = get_u16(h);
    (void)get_u16(h);
    probe = get_u32(h);
    if (probe != PF_PROBE)
        return err_set(err, JDT_E_ENDIAN,
                       "endianness probe = 0x%08lx, expected 0x%08lx: the file "
                       "was written on a machine of the other byte order",
                       (unsigned long)probe, (unsigned long)PF_PROBE);
    if (major != PF_MAJOR)
        return err_set(err, JDT_E_VERSION,
                       "format major version = %u; this library reads %u",
                       (unsigned)major, (unsigned)PF_MAJOR);
    memcpy(&crc, h->b + PF_CRC_AT, 4);
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    /* (a fuzz build, tools/fuzz, skips this check so that mutated headers
     * reach the field checks behind it) */
    if (crc != crc32c(0, h->b, PF_CRC_AT))
#else
    if (0)
#endif
        return err_set(err, JDT_E_HEADER_CRC,
                       "header checksum = 0x%08lx, computed 0x%08lx",
                       (unsigned long)crc,
                       (unsigned long)crc32c(0, h->b, PF_CRC_AT));
    esz = get_u16(h);
    csz = get_u16(h);
    hsize = get_u32(h);
    if (esz != 2 || csz != 8 || hsize != PF_HEADER)
        return err_set(err, JDT_E_HEADER_FIELD,
                       "element sizes = (%u, %u), header size = %lu: expected "
                       "(2, 8) and %u",
                       (unsigned)esz, (unsigned)csz, (unsigned long)hsize,
                       PF_HEADER);
    p->grid.theta3.n = get_i32(h);
    p->grid.dtheta3.n = get_i32(h);
    p->grid.tau3.n = get_i32(h);
    p->grid.stages = get_i32(h);
    get_axis(h, &p->grid.theta3);
    get_axis(h, &p->grid.dtheta3);
    get_axis(h, &p->grid.tau3);
    for (i = 0; i < 3; i++)
        p->robot.length[i] = get_f64(h);
    for (i = 0; i < 3; i++)
        p->robot.mass[i] = get_f64(h);
    p->path.start[0] = get_f64(h);
    p->path.start[1] = get_f64(h);
    p->path.end[0] = get_f64(h);
    p->path.end[1] = get_f64(h);
    p->path.duration = get_f64(h);
    p->path.profile = get_i32(h);
    p->criterion = get_i32(h);
    p->interp = get_i32(h);
    p->elbow = get_i32(h);
    p->start_theta3 = get_f64(h);
    p->start_dtheta3 = get_f64(h);
    p->sing_min = get_f64(h);
    p->a1_min = get_f64(h);
    p->terminal_tol = get_f64(h);
    m->completed = get_i32(h);
    (void)get_u32(h);
    payload_off = get_u64(h);
    payload_bytes = get_u64(h);
    cost0_off = get_u64(h);
    crc_off = get_u64(h);
    file_size = get_u64(h);
    m->cost_start = get_f64(h);
    m->crc_table_crc = get_u32(h);
    m->cost0_crc = get_u32(h);

    if ((rc = jdt_problem_validate(p, &e)))
        return err_set(err, JDT_E_HEADER_FIELD, "header field: %s",
                       e.message);
    layout_of(&p->grid, &m->L);
    if (payload_off != m->L.payload_off ||
        payload_bytes != m->L.payload_bytes || cost0_off != m->L.cost0_off ||
        crc_off != m->L.crc_off || file_size != m->L.file_size)
        return err_set(err, JDT_E_HEADER_FIELD,
                       "section offsets (payload %llu + %llu, cost %llu, crc "
                       "%llu, size %llu) disagree with the dimensions %ld x "
                       "%ld x %ld stages",
                       (unsigned long long)payload_off,
                       (unsigned long long)payload_bytes,
                       (unsigned long long)cost0_off,
                       (unsigned long long)crc_off,
                       (unsigned long long)file_size, (long)p->grid.theta3.n,
                       (long)p->grid.dtheta3.n, (long)p->grid.stages);
    if (file_len != file_size)
        return err_set(err, JDT_E_FILE_SIZE,
                       "file is %llu bytes; its header says %llu",
                       (unsigned long long)file_len,
                       (unsigned long long)file_size);
    if (m->completed != p->grid.stages)
        return err_set(err, JDT_E_INCOMPLETE,
                       "%ld of %ld stages completed", (long)m->completed,
                       (long)p->grid.stages);
    return JDT_OK;
}

/* ---- writer ---- */

struct pf_writer {
    int fd;
    char *path, *tmp, *ckpt, *dir;
    int ckfd;        /* checkpoint file, -1 until the first checkpoint */
    int ckslot;      /* the slot the next checkpoint writes */
    uint32_t hdr_crc; /* CRC-32C of the partial file's initial header */
    pf_meta m;
    uint32_t *crc;
    int16_t *slab; /* two slabs: stage k fills slab + (k & 1) nodes, so
                      one can be written while the next is filled */
    int own_slab;  /* slab is ours to free */
};

/* Thread-safe text of an errno value (POSIX strerror_r). */
static const char *errno_text(int e, char *buf, size_t n)
{
    if (strerror_r(e, buf, n) != 0)
        snprintf(buf, n, "errno %d", e);
    return buf;
}

static int io_err(jdt_error *err, int code, const char *what, const char *path,
                  int e)
{
    char b[128];
    return err_set(err, code, "%s \"%s\": %s", what, path,
                   errno_text(e, b, sizeof b));
}

/* Reserve [0, size) by writing zeros, where posix_fallocate is not
 * supported: a sparse file would turn a full disk into SIGBUS later. */
static int zero_fill(int fd, uint64_t size)
{
    static const unsigned char zeros[65536];
    uint64_t off = 0;
    while (off < size) {
        const size_t n = size - off < sizeof zeros ? (size_t)(size - off)
                                                   : sizeof zeros;
        const ssize_t k = pwrite(fd, zeros, n, (off_t)off);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            return errno;
        }
        off += (uint64_t)k;
    }
    return 0;
}

/* Reserve [0, bytes) of fd (posix_fallocate, or zeros where that is not
 * supported), so that a full disk fails now with JDT_E_NOSPACE rather than
 * later; `what` and `path` name it in the message. */
static int reserve(int fd, uint64_t bytes, const char *what, const char *path,
                   jdt_error *err)
{
    char b[128];
    int e = posix_fallocate(fd, 0, (off_t)bytes);
    if (e == EINVAL || e == EOPNOTSUPP)
        e = zero_fill(fd, bytes);
    if (!e)
        return JDT_OK;
    return err_set(err, e == ENOSPC || e == EFBIG ? JDT_E_NOSPACE : JDT_E_IO,
                   "cannot reserve %llu bytes for %s \"%s\": %s",
                   (unsigned long long)bytes, what, path,
                   errno_text(e, b, sizeof b));
}

static int write_all(int fd, const void *buf, size_t n, uint64_t off,
                     const char *path, jdt_error *err)
{
    const unsigned char *p = (const unsigned char *)buf;
    while (n) {
        ssize_t k = pwrite(fd, p, n > (1u << 30) ? (1u << 30) : n, (off_t)off);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            return io_err(err, errno == ENOSPC ? JDT_E_NOSPACE : JDT_E_IO,
                          "cannot write", path, errno);
        }
        p += k;
        n -= (size_t)k;
        off += (uint64_t)k;
    }
    return JDT_OK;
}

int pf_create(const char *path, const jdt_problem *p, pf_writer **out,
              jdt_error *err)
{
    pf_writer *w;
    const char *slash, *base;
    size_t n = strlen(path);
    hdr_buf h;
    int rc;

    *out = NULL;
    if (n == 0)
        return err_set(err, JDT_E_CREATE, "output path is empty");
    w = calloc(1, sizeof *w);
    if (!w)
        return err_set(err, JDT_E_NOMEM, "out of memory");
    w->fd = -1;
    w->path = malloc(n + 1);
    w->tmp = malloc(n + 48);
    w->ckpt = malloc(n + 48);
    w->dir = malloc(n + 2);
    w->ckfd = -1;
    if (w->tmp)
        w->tmp[0] = '\0';
    if (w->ckpt)
        w->ckpt[0] = '\0';
    w->crc = calloc((size_t)p->grid.stages, sizeof *w->crc);
    if (!w->path || !w->tmp || !w->ckpt || !w->dir || !w->crc) {
        pf_abort(w);
        return err_set(err, JDT_E_NOMEM, "out of memory");
    }
    memcpy(w->path, path, n + 1);
    slash = strrchr(path, '/');
    base = slash ? slash + 1 : path;
    {
        struct stat st;
        if (*base == '\0' || (stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
            pf_abort(w);
            return err_set(err, JDT_E_CREATE,
                           "output path \"%s\" names a directory", path);
        }
    }
    if (slash) {
        size_t dl = (size_t)(slash - path);
        if (dl == 0)
            dl = 1;
        memcpy(w->dir, path, dl);
        w->dir[dl] = '\0';
    } else {
        strcpy(w->dir, ".");
    }
    /* ".NAME.partial": one name per target, so an interrupted solve can be
     * resumed; an exclusive lock makes it ours (a second solve into the same
     * target fails with JDT_E_BUSY), and the inode check makes sure the
     * locked file is still the one at that name (not one just renamed into
     * place by a solve that finished meanwhile).  Mode 0666 less the
     * umask, like any new file. */
    snprintf(w->tmp, n + 48, "%.*s.%s.partial", (int)(base - path), path, base);
    snprintf(w->ckpt, n + 48, "%.*s.%s.ckpt", (int)(base - path), path, base);
    {
        int tries;
        for (tries = 0; tries < 16; tries++) {
            struct stat a, b;
            w->fd = open(w->tmp, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
            if (w->fd < 0)
                break;
            if (flock(w->fd, LOCK_EX | LOCK_NB)) {
                const int e = errno;
                close(w->fd);
                w->fd = -1;
                w->tmp[0] = '\0'; /* not ours to remove */
                if (e == EWOULDBLOCK) {
                    pf_abort(w);
                    return err_set(err, JDT_E_BUSY,
                                   "another solve is writing \"%s\" (its "
                                   "partial file is locked)",
                                   path);
                }
                rc = io_err(err, JDT_E_CREATE, "cannot lock the partial file of",
                            path, e);
                pf_abort(w);
                return rc;
            }
            if (fstat(w->fd, &a) == 0 && stat(w->tmp, &b) == 0 &&
                a.st_ino == b.st_ino && a.st_dev == b.st_dev)
                break;
            close(w->fd); /* renamed or removed meanwhile: try again */
            w->fd = -1;
        }
    }
    if (w->fd < 0) {
        rc = io_err(err, JDT_E_CREATE, "cannot create a file beside", path,
                    errno);
        w->tmp[0] = '\0';
        pf_abort(w);
        return rc;
    }
    w->m.p = *p;
    layout_of(&p->grid, &w->m.L);
    w->m.completed = 0;
    w->m.cost_start = NAN;
    /* reserve the whole file now: a full disk fails here, not at the end */
    if ((rc = reserve(w->fd, w->m.L.file_size, "the policy", path, err))) {
        pf_abort(w);
        return rc;
    }
    if (ftruncate(w->fd, (off_t)w->m.L.file_size)) { /* a longer old one */
        rc = io_err(err, JDT_E_IO, "cannot size", w->tmp, errno);
        pf_abort(w);
        return rc;
    }
    header_encode(&w->m, &h);
    /* over the bytes before the stored CRC: a CRC over data and its own
     * CRC is the same constant for every header */
    w->hdr_crc = crc32c(0, h.b, PF_CRC_AT);
    if ((rc = write_all(w->fd, h.b, PF_HEADER, 0, w->tmp, err))) {
        pf_abort(w);
        return rc;
    }
    *out = w;
    return JDT_OK;
}

/* ---- checkpoints ----
 *
 * ".NAME.ckpt" holds two slots, written alternately, so a crash while one
 * is written leaves the other intact.  A slot is a 64-byte header and its
 * data: the CRC of every slab (stages k..N-1 meaningful) and V_k, the
 * cost-to-go of its first completed stage.  Written in this order: the
 * partial file's slabs are synced, then the slot's data, a sync, the
 * slot's header (with the CRC of the data and of itself), a sync.  A slot
 * is used only if both CRCs hold, it names this partial file's header
 * (same problem, same layout) and every slab k..N-1 of the partial file
 * still has its recorded CRC; otherwise the solve starts from scratch. */

#define CK_MAGIC "JDTCKPT\n"
#define CK_HDR 64u

static uint64_t ck_slot_bytes(const pf_writer *w)
{
    return align_up(CK_HDR + 4u * (uint64_t)w->m.p.grid.stages +
                        8u * w->m.L.nodes,
                    4096);
}

static int read_all(int fd, void *buf, size_t n, uint64_t off)
{
    unsigned char *p = (unsigned char *)buf;
    while (n) {
        const ssize_t k = pread(fd, p, n > (1u << 30) ? (1u << 30) : n, (off_t)off);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        n -= (size_t)k;
        off += (uint64_t)k;
    }
    return 0;
}

/* Offset of stage k's slab in the file. */
static uint64_t slab_off(const pf_writer *w, int32_t k)
{
    return w->m.L.payload_off + (uint64_t)k * w->m.L.slab_bytes;
}

int pf_checkpoint(pf_writer *w, int32_t k, const double *V, jdt_error *err)
{
    const uint64_t slot = ck_slot_bytes(w);
    const uint64_t base = (uint64_t)w->ckslot * slot;
    const size_t tbytes = 4u * (size_t)w->m.p.grid.stages;
    const size_t vbytes = 8u * (size_t)w->m.L.nodes;
    unsigned char h[CK_HDR];
    uint32_t crc, u32;
    int32_t i32;
    uint64_t u64;
    int rc;
    if (fdatasync(w->fd))
        return io_err(err, JDT_E_IO, "cannot sync", w->tmp, errno);
    if (w->ckfd < 0) {
        w->ckfd = open(w->ckpt, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (w->ckfd < 0)
            return io_err(err, JDT_E_CREATE, "cannot create checkpoint",
                          w->ckpt, errno);
        if ((rc = reserve(w->ckfd, 2u * slot, "checkpoint", w->ckpt, err)))
            return rc;
    }
    /* invalidate the slot's header first: a torn write then fails its CRC */
    memset(h, 0, sizeof h);
    if ((rc = write_all(w->ckfd, h, CK_HDR, base, w->ckpt, err)) ||
        (rc = write_all(w->ckfd, w->crc, tbytes, base + CK_HDR, w->ckpt, err)) ||
        (rc = write_all(w->ckfd, V, vbytes, base + CK_HDR + tbytes, w->ckpt,
                        err)))
        return rc;
    if (fdatasync(w->ckfd))
        return io_err(err, JDT_E_IO, "cannot sync", w->ckpt, errno);
    crc = crc32c(crc32c(0, w->crc, tbytes), V, vbytes);
    memcpy(h, CK_MAGIC, 8);
    u32 = 1;
    memcpy(h + 8, &u32, 4);
    i32 = k;
    memcpy(h + 12, &i32, 4);
    u64 = w->m.L.nodes;
    memcpy(h + 16, &u64, 8);
    i32 = w->m.p.grid.stages;
    memcpy(h + 24, &i32, 4);
    memcpy(h + 28, &w->hdr_crc, 4);
    memcpy(h + 32, &crc, 4);
    u32 = crc32c(0, h, CK_HDR - 4);
    memcpy(h + CK_HDR - 4, &u32, 4);
    if ((rc = write_all(w->ckfd, h, CK_HDR, base, w->ckpt, err)))
        return rc;
    if (fdatasync(w->ckfd))
        return io_err(err, JDT_E_IO, "cannot sync", w->ckpt, errno);
    w->ckslot ^= 1;
    return JDT_OK;
}

int pf_resume(pf_writer *w, double *V, int16_t *slab, int32_t *k_out)
{
    const int32_t N = w->m.p.grid.stages;
    const uint64_t slot = ck_slot_bytes(w);
    const size_t tbytes = 4u * (size_t)N;
    const size_t vbytes = 8u * (size_t)w->m.L.nodes;
    int32_t ks[2];
    uint32_t dcrc[2];
    uint32_t *table;
    int fd, s, first, found = 0;

    fd = open(w->ckpt, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return 0;
    for (s = 0; s < 2; s++) {
        unsigned char h[CK_HDR];
        uint32_t u32, hc, pc;
        int32_t k, stages;
        uint64_t nodes;
        ks[s] = -1;
        if (read_all(fd, h, CK_HDR, (uint64_t)s * slot))
            continue;
        memcpy(&hc, h + CK_HDR - 4, 4);
        memcpy(&u32, h + 8, 4);
        memcpy(&k, h + 12, 4);
        memcpy(&nodes, h + 16, 8);
        memcpy(&stages, h + 24, 4);
        memcpy(&pc, h + 28, 4);
        if (memcmp(h, CK_MAGIC, 8) != 0 || hc != crc32c(0, h, CK_HDR - 4) ||
            u32 != 1 || nodes != w->m.L.nodes || stages != N ||
            pc != w->hdr_crc || k < 0 || k > N - 1)
            continue;
        ks[s] = k;
        memcpy(&dcrc[s], h + 32, 4);
    }
    /* most progress (lowest k) first; invalid slots have k = -1 */
    first = ks[1] >= 0 && (ks[0] < 0 || ks[1] < ks[0]);
    table = malloc(tbytes);
    for (s = 0; table && s < 2 && !found; s++) {
        const int sl = s ^ first;
        const uint64_t base = (uint64_t)sl * slot;
        int32_t k;
        int ok = 1;
        if (ks[sl] < 0 || read_all(fd, table, tbytes, base + CK_HDR) ||
            read_all(fd, V, vbytes, base + CK_HDR + tbytes) ||
            crc32c(crc32c(0, table, tbytes), V, vbytes) != dcrc[sl])
            continue;
        for (k = ks[sl]; k < N && ok; k++) {
            ok = read_all(w->fd, slab, (size_t)w->m.L.slab_bytes,
                          slab_off(w, k)) == 0 &&
                 crc32c(0, slab, (size_t)w->m.L.slab_bytes) == table[k];
        }
        if (!ok)
            continue;
        memcpy(w->crc, table, tbytes);
        w->m.completed = N - ks[sl];
        w->ckslot = sl ^ 1; /* keep the slot just loaded intact */
        *k_out = ks[sl];
        found = 1;
    }
    free(table);
    close(fd);
    return found;
}

/* Stage k's half of the two slabs. */
static int16_t *slab_of(const pf_writer *w, int32_t k)
{
    return w->slab + (size_t)(k & 1) * (size_t)w->m.L.nodes;
}

int16_t *pf_stage_begin(pf_writer *w, int32_t k, jdt_error *err, int *rc)
{
    if (!w->slab) {
        w->own_slab = 1;
        w->slab = malloc(2u * (size_t)w->m.L.slab_bytes);
        if (!w->slab) {
            *rc = err_set(err, JDT_E_NOMEM,
                          "cannot allocate two %llu-byte stage slabs",
                          (unsigned long long)w->m.L.slab_bytes);
            return NULL;
        }
    }
    *rc = 0;
    return slab_of(w, k);
}

/* The slab goes to the file with pwrite from one reused buffer: its pages
 * never become part of this process (no mapping of the file while it is
 * written), and the page cache writes them back and lets them go. */
int pf_stage_end(pf_writer *w, int32_t k, jdt_error *err)
{
    const int16_t *slab = slab_of(w, k);
    const size_t len = (size_t)w->m.L.slab_bytes;
    int rc;
    w->crc[k] = crc32c(0, slab, len);
    if ((rc = write_all(w->fd, slab, len, slab_off(w, k), w->tmp, err)))
        return rc;
#ifdef POSIX_FADV_DONTNEED
    /* Let the page cache go too: this slab's pages start their write-back,
     * and those of the slab two stages back, written back by now, are
     * dropped, so that a solve keeps a few slabs' worth of page cache and
     * reuses those pages (fresh pages cost more than the copy: a 0.9 GB
     * policy took 2.7 s of CPU in pwrite on this project's machine,
     * recycled pages 0.25 s).  Advice only: failures change nothing. */
    (void)posix_fadvise(w->fd, (off_t)slab_off(w, k), (off_t)len, POSIX_FADV_DONTNEED);
    if (k + 2 < w->m.p.grid.stages)
        (void)posix_fadvise(w->fd, (off_t)slab_off(w, k + 2), (off_t)len,
                            POSIX_FADV_DONTNEED);
#endif
    w->m.completed++;
    return JDT_OK;
}

/* Scratch memory for the solver that lives in a file beside the policy,
 * mapped shared: its pages are the page cache's, which can write them
 * out, not anonymous memory.  The file is unlinked as soon as it is open,
 * so it cannot outlive the process; its blocks are reserved first, so a
 * full disk fails here rather than as SIGBUS later. */
void *pf_scratch_map(pf_writer *w, size_t bytes, jdt_error *err, int *rc)
{
    const size_t n = strlen(w->tmp) + 16;
    char *name = malloc(n);
    void *map;
    int fd, e;
    if (!name) {
        *rc = err_set(err, JDT_E_NOMEM, "out of memory");
        return NULL;
    }
    snprintf(name, n, "%s.v", w->tmp);
    unlink(name); /* a leftover of a killed solve: the lock makes it ours */
    fd = open(name, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
        *rc = io_err(err, JDT_E_CREATE, "cannot create scratch file", name,
                     errno);
        free(name);
        return NULL;
    }
    unlink(name);
    if ((*rc = reserve(fd, bytes, "cost-to-go scratch beside", w->path, err))) {
        close(fd);
        free(name);
        return NULL;
    }
    map = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    e = errno;
    close(fd); /* the mapping keeps the file */
    if (map == MAP_FAILED) {
        *rc = io_err(err, JDT_E_IO, "cannot map scratch file", name, e);
        free(name);
        return NULL;
    }
    free(name);
    *rc = 0;
    return map;
}

void pf_use_slab(pf_writer *w, int16_t *buf)
{
    if (w->own_slab)
        free(w->slab);
    w->own_slab = 0;
    w->slab = buf;
}

void pf_scratch_unmap(void *map, size_t bytes)
{
    if (map)
        munmap(map, bytes);
}

static int sync_dir(const char *dir, jdt_error *err)
{
    int fd = open(dir, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return io_err(err, JDT_E_IO, "cannot open directory", dir, errno);
    if (fsync(fd) && errno != EINVAL) {
        int e = errno;
        close(fd);
        return io_err(err, JDT_E_IO, "cannot sync directory", dir, e);
    }
    close(fd);
    return JDT_OK;
}

int pf_commit(pf_writer *w, const double *cost0, double cost_start,
              jdt_error *err)
{
    const size_t stages = (size_t)w->m.p.grid.stages;
    const size_t cbytes = (size_t)w->m.L.nodes * 8u;
    hdr_buf h;
    int rc;
    w->m.cost_start = cost_start;
    w->m.cost0_crc = crc32c(0, cost0, cbytes);
    w->m.crc_table_crc = crc32c(0, w->crc, stages * 4u);
    if ((rc = write_all(w->fd, cost0, cbytes, w->m.L.cost0_off, w->tmp, err)) ||
        (rc = write_all(w->fd, w->crc, stages * 4u, w->m.L.crc_off, w->tmp,
                        err)))
        goto fail;
    if (fsync(w->fd)) {
        rc = io_err(err, JDT_E_IO, "cannot sync", w->tmp, errno);
        goto fail;
    }
    header_encode(&w->m, &h);
    if ((rc = write_all(w->fd, h.b, PF_HEADER, 0, w->tmp, err)))
        goto fail;
    if (fsync(w->fd)) {
        rc = io_err(err, JDT_E_IO, "cannot sync", w->tmp, errno);
        goto fail;
    }
    /* the lock stays held (fd open) across the rename: nobody can take the
     * partial name's file while it becomes the target */
    if (rename(w->tmp, w->path)) {
        rc = io_err(err, JDT_E_CREATE, "cannot rename the finished file to",
                    w->path, errno);
        goto fail;
    }
    w->tmp[0] = '\0';
    rc = sync_dir(w->dir, err);
    pf_abort(w); /* removes the checkpoint */
    return rc;
fail:
    pf_abort(w);
    return rc;
}

void pf_abort(pf_writer *w) { pf_abort_keep(w, 0); }

void pf_abort_keep(pf_writer *w, int keep)
{
    if (!w)
        return;
    if (w->own_slab)
        free(w->slab);
    if (!keep) {
        /* while the lock is held: nobody else can be using these names */
        if (w->ckpt && w->ckpt[0] && w->fd >= 0)
            unlink(w->ckpt);
        if (w->tmp && w->tmp[0])
            unlink(w->tmp);
    }
    if (w->ckfd >= 0)
        close(w->ckfd);
    if (w->fd >= 0)
        close(w->fd);
    free(w->path);
    free(w->tmp);
    free(w->ckpt);
    free(w->dir);
    free(w->crc);
    free(w);
}

/* ---- reader ---- */

int jdt_policy_open(const char *path, jdt_policy **out, jdt_error *err)
{
    jdt_policy *pol;
    struct stat st;
    hdr_buf h;
    pf_meta m;
    ssize_t got;
    int fd, rc;
    void *map;

    if (!out)
        return err_set(err, JDT_E_NULL, "out is NULL");
    *out = NULL;
    if (!path)
        return err_set(err, JDT_E_NULL, "path is NULL");
    fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return io_err(err, JDT_E_OPEN, "cannot open policy file", path, errno);
    if (fstat(fd, &st)) {
        rc = io_err(err, JDT_E_IO, "cannot stat", path, errno);
        close(fd);
        return rc;
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return err_set(err, JDT_E_OPEN, "\"%s\" is not a regular file", path);
    }
    memset(&h, 0, sizeof h);
    got = st.st_size >= (off_t)PF_HEADER ? pread(fd, h.b, PF_HEADER, 0) : 0;
    if (got < 0) {
        rc = io_err(err, JDT_E_IO, "cannot read", path, errno);
        close(fd);
        return rc;
    }
    if ((rc = header_decode(&h, got == (ssize_t)PF_HEADER ? (uint64_t)st.st_size
                                                          : 0,
                            &m, err))) {
        close(fd);
        if (err) {
            char msg[sizeof err->message];
            memcpy(msg, err->message, sizeof msg);
            snprintf(err->message, sizeof err->message, "%.100s: %.200s", path,
                     msg);
        }
        return rc;
    }
    if (m.L.file_size > (uint64_t)SIZE_MAX) {
        close(fd);
        return err_set(err, JDT_E_FILE_SIZE,
                       "%s: %llu bytes do not fit this address space", path,
                       (unsigned long long)m.L.file_size);
    }
    map = mmap(NULL, (size_t)m.L.file_size, PROT_READ, MAP_SHARED, fd, 0);
    rc = errno;
    if (map == MAP_FAILED) {
        close(fd);
        return io_err(err, JDT_E_IO, "cannot map policy file", path, rc);
    }
    pol = calloc(1, sizeof *pol);
    if (!pol) {
        munmap(map, (size_t)m.L.file_size);
        close(fd);
        return err_set(err, JDT_E_NOMEM, "out of memory");
    }
    /* the descriptor stays open: every access checks the file still has
     * its size (a truncated mapping would raise SIGBUS) */
    pol->fd = fd;
    pol->problem = m.p;
    task_ctx_init(&pol->task, &pol->problem);
    pol->map = map;
    pol->map_len = (size_t)m.L.file_size;
    pol->controls =
        (const int16_t *)(const void *)((unsigned char *)map + m.L.payload_off);
    pol->cost0 =
        (const double *)(const void *)((unsigned char *)map + m.L.cost0_off);
    pol->slab_crc =
        (const uint32_t *)(const void *)((unsigned char *)map + m.L.crc_off);
    pol->slab_elems = (size_t)m.L.nodes;
    pol->cost_start = m.cost_start;
    pol->crc_table_crc = m.crc_table_crc;
    pol->cost0_crc = m.cost0_crc;
    *out = pol;
    return JDT_OK;
}

void jdt_policy_close(jdt_policy *pol)
{
    if (!pol)
        return;
    munmap(pol->map, pol->map_len);
    close(pol->fd);
    free(pol);
}

int pf_check_size(const jdt_policy *pol, jdt_error *err)
{
    struct stat st;
    if (fstat(pol->fd, &st))
        return io_err(err, JDT_E_IO, "cannot stat", "policy file", errno);
    if ((uint64_t)st.st_size < (uint64_t)pol->map_len)
        return err_set(err, JDT_E_FILE_SIZE,
                       "the policy file shrank to %llu bytes while open (it "
                       "has %llu): it was truncated or rewritten in place",
                       (unsigned long long)st.st_size,
                       (unsigned long long)pol->map_len);
    return JDT_OK;
}

int jdt_policy_verify(const jdt_policy *pol, jdt_error *err)
{
    int32_t k;
    int rc;
    size_t stages;
    if (!pol)
        return err_set(err, JDT_E_NULL, "policy is NULL");
    if ((rc = pf_check_size(pol, err)))
        return rc;
    stages = (size_t)pol->problem.grid.stages;
    if (crc32c(0, pol->slab_crc, stages * 4u) != pol->crc_table_crc)
        return err_set(err, JDT_E_SLAB_CRC,
                       "stage checksum table: checksum 0x%08lx, stored 0x%08lx",
                       (unsigned long)crc32c(0, pol->slab_crc, stages * 4u),
                       (unsigned long)pol->crc_table_crc);
    if (crc32c(0, pol->cost0, pol->slab_elems * 8u) != pol->cost0_crc)
        return err_set(err, JDT_E_SLAB_CRC,
                       "stage-0 cost table: checksum 0x%08lx, stored 0x%08lx",
                       (unsigned long)crc32c(0, pol->cost0,
                                             pol->slab_elems * 8u),
                       (unsigned long)pol->cost0_crc);
    for (k = 0; k < pol->problem.grid.stages; k++) {
        const uint32_t c =
            crc32c(0, pol->controls + (size_t)k * pol->slab_elems,
                   pol->slab_elems * 2u);
        if (c != pol->slab_crc[k])
            return err_set(err, JDT_E_SLAB_CRC,
                           "stage %ld: checksum 0x%08lx, stored 0x%08lx",
                           (long)k, (unsigned long)c,
                           (unsigned long)pol->slab_crc[k]);
    }
    return JDT_OK;
}

int jdt_policy_problem(const jdt_policy *pol, jdt_problem *out, jdt_error *err)
{
    if (!pol || !out)
        return err_set(err, JDT_E_NULL, "%s is NULL", pol ? "out" : "policy");
    *out = pol->problem;
    return JDT_OK;
}

int jdt_policy_controls(const jdt_policy *pol, const int16_t **data,
                        int32_t dims[3], jdt_error *err)
{
    if (!pol || !data || !dims)
        return err_set(err, JDT_E_NULL, "%s is NULL",
                       !pol ? "policy" : !data ? "data" : "dims");
    *data = pol->controls;
    dims[0] = pol->problem.grid.stages;
    dims[1] = pol->problem.grid.theta3.n;
    dims[2] = pol->problem.grid.dtheta3.n;
    return JDT_OK;
}

size_t jdt_policy_stages(const jdt_policy *pol)
{
    return pol ? (size_t)pol->problem.grid.stages : 0;
}

int jdt_policy_cost0(const jdt_policy *pol, double theta3, double dtheta3,
                     double *cost, jdt_error *err)
{
    const jdt_grid *g;
    int rc;
    if (!pol || !cost)
        return err_set(err, JDT_E_NULL, "%s is NULL", pol ? "cost" : "policy");
    if ((rc = pf_check_size(pol, err)))
        return rc;
    g = &pol->problem.grid;
    if (!isfinite(theta3) || !isfinite(dtheta3))
        return err_set(err, JDT_E_ARGUMENT,
                       "(theta3, dtheta3) = (%.17g, %.17g): must be finite",
                       theta3, dtheta3);
    if ((rc = grid_check_state(g, theta3, dtheta3, err)))
        return rc;
    *cost = lookup_cost(pol->cost0, &g->theta3, axis_step(&g->theta3),
                        &g->dtheta3, axis_step(&g->dtheta3),
                        pol->problem.interp, theta3, dtheta3);
    return JDT_OK;
}

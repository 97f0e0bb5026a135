/*
 * runs_avx2.h - three loops of the run search for the AVX2 build of
 * kernel_avx512.c, written on 256-bit halves with the lane masks kept as
 * vectors: the walk (pass 1 of runs_walk_x), the bilinear tight bound's
 * quadratics (pass 1 of runs_tight) and the row kernel's scan of each
 * vector's surviving controls (rows_loop and lanes_loop, each half over
 * its own lanes' union or each lane its own).
 *
 * The emulation (avx512_on_avx2.h) turns each compare into an 8-bit mask
 * (two VMOVMSKPD, a shift and an OR) and each masked operation back into
 * lanes (two table loads), and holds twice the vectors that AVX2's
 * sixteen registers take: the walk took about 250 instructions a step
 * for eight lanes, a third of them mask traffic and spills, and the
 * tight pass about 670 a run.  Here a compare gives the lanes that the
 * blends take directly; only loop exits, branches and the masks that
 * the eight-lane code reads back take the bits.  Each half also stops
 * on its own: a half walks until its four lanes stop, and a run's
 * quadratic is formed only in a half that has a lane of it.
 *
 * Invariants:
 *  - Every active lane computes the same operations, in the same order
 *    and with the same operand order (x86 min, _OQ predicates, ROUNDPD's
 *    modes), as the loop it replaces in kernel_avx512.c, so the runs, the
 *    cells, the least bound and its run and the active lanes it leaves
 *    are the same bits in every lane that was active at that run.
 *  - Each half walks until its own four lanes stop.  A run at which a
 *    lane is not active has the bound +inf, as the eight-lane loop gives
 *    it, and what follows reads such a run only through that bound
 *    (runs_tight takes only runs under +inf; nearest pass 2 those at most
 *    the threshold, which is +inf only where the first cost is, and then
 *    the reach leaves the walk's controls the lane's own and the hull is
 *    clipped to them); its other fields are +inf here, its cell (0, 0)
 *    and not tiny, where the eight-lane loop left whatever the lane's
 *    stepping gave.
 *  - runs_tight's entries are the eight-lane loop's: one for each run
 *    with a lane in inc, the same bits in the lanes that form its
 *    quadratic (tl: inc and not tiny); in a half with no lane in tl, M,
 *    zv, ia2, Qv and dl are 0 here (the eight-lane loop computes them
 *    for every lane of a run with a lane in tl, and leaves them as they
 *    were in a run with none), which nothing reads: pass 3 takes them in
 *    cv only, and cv is in tl.
 *  - The node indices are compared unsigned (a row or column off the grid
 *    on either side fails), as _mm512_mask_cmp_epu64_mask does.
 *  - The gathers read no lane outside their mask (e8_g64: four loads, or
 *    VGATHER under -DE8_HW_GATHER, as the emulation's).
 * Included by kernel_avx512.c in its AVX2 build only (JDT_KERNEL_ON_AVX2),
 * after avx512_on_avx2.h and the run search's types.
 */
#ifndef JDT_RUNS_AVX2_H
#define JDT_RUNS_AVX2_H

#define W2 static inline __attribute__((always_inline, target("avx2,fma")))
/* half h (0 low, 1 high) of an e8d or e8i lvalue, itself an lvalue */
#define W2H(x) (*(h ? &(x).hi : &(x).lo))

/* the unsigned a <= b of int64 lanes, as lanes of all ones: b holds
 * top ^ sign (sb the sign bit) */
W2 __m256d w2_le_u(__m256i a, __m256i bs, __m256i sb)
{
    return _mm256_castsi256_pd(
        _mm256_xor_si256(_mm256_cmpgt_epi64(_mm256_xor_si256(a, sb), bs), _mm256_set1_epi64x(-1)));
}

/* runs_node_q on one half: the run's V (nearest) or its cell's least
 * corner (bilinear), +inf off the grid or outside m */
W2 __m256d w2_node(const kern_grid *K, const scan *s, int h, __m256d m, __m256i i, __m256i j,
                   __m256i k, __m256i tis, __m256i tjs, __m256i sb, __m256i ti, __m256i tj,
                   int nearest)
{
    const __m256d inf = _mm256_set1_pd(INFINITY);
    m = _mm256_and_pd(m, _mm256_and_pd(w2_le_u(i, tis, sb), w2_le_u(j, tjs, sb)));
    if (nearest)
        return e8_g64(inf, s->V, k, m, 8);
    /* bilinear: a position at n - 1 reads cell n - 2 */
    k = _mm256_sub_epi64(k, _mm256_and_si256(_mm256_cmpeq_epi64(i, ti), W2H(s->nwq)));
    k = _mm256_sub_epi64(k, _mm256_and_si256(_mm256_cmpeq_epi64(j, tj), _mm256_set1_epi64x(1)));
    return e8_g64(inf, K->C, k, m, 8);
}

/* The four corners r[0..3] = V at (i, j), (i, j + 1), (i + 1, j),
 * (i + 1, j + 1) of the cells (fi, fj) (integral doubles) in half h, 0
 * outside m: cost_bilinear's and runs_tight's reads */
W2 void w2_cell(const scan *s, int h, __m256d fi, __m256d fj, __m256d m, __m256d r[4])
{
    const __m256d zero = _mm256_setzero_pd();
    const __m256i o = e8_cvtt64(_mm256_add_pd(_mm256_mul_pd(fi, W2H(s->nwd)), fj));
    const __m256i o1 = _mm256_add_epi64(o, W2H(s->nwq));
    e8_gather_pair4(zero, s->V, o, m, &r[0], &r[1]);
    e8_gather_pair4(zero, s->V, o1, m, &r[2], &r[3]);
}

W2 unsigned w2_bits(__m256d lo, __m256d hi)
{
    return (unsigned)_mm256_movemask_pd(lo) | ((unsigned)_mm256_movemask_pd(hi) << 4);
}

/* One half's walk: four lanes, from their state in; the runs' lanes of
 * this half (run, cell), the least bound and its run, and the active
 * lanes out; returns the steps taken.  The high half (h 1) runs after
 * the low one, which took nlo steps. */
W2 int32_t w2_half(const kern_grid *K, const scan *s, int nearest, int h, int32_t nlo, int32_t cap,
                   __m256d *actp, __m256d nbw, __m256d nbt, __m256i ii, __m256i jj, __m256i kk,
                   __m256d fs, __m256d s0, __m256d x1, __m256d eps, __m256d ru, __m256d uv,
                   __m256d dv, __m256d dc, __m256d gw, __m256d gt, __m256i sg, __m256i sgn,
                   __m256i ti, __m256i tj, __m256d *Lminp, __m256d *mfsp, __m256d *mcbp,
                   runs_run *run, runs_cell *cell)
{
    const __m256d inf = _mm256_set1_pd(INFINITY), eps2 = _mm256_add_pd(eps, eps);
    const __m256i sb = _mm256_set1_epi64x((long long)0x8000000000000000ULL);
    const __m256i tis = _mm256_xor_si256(ti, sb), tjs = _mm256_xor_si256(tj, sb);
    __m256d act = *actp, Lmin = *Lminp, mfs = *mfsp, mcb = *mcbp;
    __m256d lastw = _mm256_setzero_pd();
    int32_t it;
    for (it = 0; it < cap && !_mm256_testz_pd(act, act); it++) {
        const __m256d e = _mm256_min_pd(_mm256_min_pd(nbw, nbt), x1);
        const __m256d mw = _mm256_cmp_pd(nbw, nbt, _CMP_LE_OQ);
        const __m256i mwi = _mm256_castpd_si256(mw);
        const __m256d fa = _mm256_round_pd(_mm256_sub_pd(e, eps), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
        const __m256d cb = _mm256_round_pd(_mm256_add_pd(e, eps), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
        __m256d Vr = w2_node(K, s, h, act, ii, jj, kk, tis, tjs, sb, ti, tj, nearest);
        /* a run shorter than 2 eps after a crossing */
        const __m256d tiny = it ? _mm256_and_pd(act, _mm256_cmp_pd(_mm256_sub_pd(e, s0), eps2, _CMP_LT_OQ))
                                : _mm256_setzero_pd();
        __m256d LB, lt;
        KP_N(lane_steps, __builtin_popcount((unsigned)_mm256_movemask_pd(act)));
        if (!nearest) {
            W2H(cell[it].i) = ii;
            W2H(cell[it].j) = jj;
            W2H(cell[it].e) = e;
            /* the high half adds its bits to the low half's where that
             * reached this run (it walks first; else w2_tail keeps them 0) */
            cell[it].tiny = (__mmask8)(h ? (it < nlo ? cell[it].tiny & 15u : 0u) |
                                               ((unsigned)_mm256_movemask_pd(tiny) << 4)
                                         : (unsigned)_mm256_movemask_pd(tiny));
        }
        if (!_mm256_testz_pd(tiny, tiny)) {
            /* the corner node of the other order too: (i + di, j - di),
             * di = sg after a dtheta3 crossing, -sg after a theta3 one */
            const __m256i lw = _mm256_castpd_si256(lastw);
            const __m256i di = _mm256_blendv_epi8(_mm256_sub_epi64(_mm256_setzero_si256(), sg), sg, lw);
            const __m256i dk = _mm256_blendv_epi8(_mm256_sub_epi64(sg, sgn), _mm256_sub_epi64(sgn, sg), lw);
            const __m256d o = w2_node(K, s, h, tiny, _mm256_add_epi64(ii, di), _mm256_sub_epi64(jj, di),
                                      _mm256_add_epi64(kk, dk), tis, tjs, sb, ti, tj, nearest);
            Vr = _mm256_blendv_pd(Vr, _mm256_min_pd(Vr, o), tiny);
        }
        {
            /* the bound over the run's controls [fs, cb] (+inf if none) */
            const __m256d xl = _mm256_min_pd(_mm256_max_pd(ru, fs), cb);
            const __m256d d = _mm256_sub_pd(xl, uv);
            LB = _mm256_add_pd(_mm256_add_pd(dv, _mm256_mul_pd(dc, _mm256_mul_pd(d, d))), Vr);
            LB = _mm256_blendv_pd(inf, LB, _mm256_and_pd(act, _mm256_cmp_pd(fs, cb, _CMP_LE_OQ)));
        }
        /* the first run of the least bound (strict <) */
        lt = _mm256_cmp_pd(LB, Lmin, _CMP_LT_OQ);
        Lmin = _mm256_blendv_pd(Lmin, LB, lt);
        mfs = _mm256_blendv_pd(mfs, fs, lt);
        mcb = _mm256_blendv_pd(mcb, cb, lt);
        W2H(run[it].lb) = LB;
        W2H(run[it].fs) = fs;
        W2H(run[it].cb) = cb;
        W2H(run[it].v) = Vr;
        /* the next run */
        nbw = _mm256_blendv_pd(nbw, _mm256_add_pd(nbw, gw), mw);
        nbt = _mm256_blendv_pd(_mm256_add_pd(nbt, gt), nbt, mw);
        jj = _mm256_add_epi64(jj, _mm256_and_si256(mwi, sg));
        ii = _mm256_add_epi64(ii, _mm256_andnot_si256(mwi, sg));
        kk = _mm256_add_epi64(kk, _mm256_blendv_epi8(sgn, sg, mwi));
        lastw = mw;
        s0 = e;
        fs = fa;
        act = _mm256_and_pd(act, _mm256_cmp_pd(e, x1, _CMP_LT_OQ));
    }
    *actp = act;
    *Lminp = Lmin;
    *mfsp = mfs;
    *mcbp = mcb;
    return it;
}

/* A half's runs from step it0 to it1, after its lanes stopped: what the
 * eight-lane loop leaves in lanes that are not active (a bound of +inf),
 * the rest +inf and cells (0, 0) that nothing reads. */
W2 void w2_tail(int nearest, int h, int32_t it0, int32_t it1, runs_run *run, runs_cell *cell)
{
    const __m256d inf = _mm256_set1_pd(INFINITY);
    int32_t it;
    for (it = it0; it < it1; it++) {
        W2H(run[it].lb) = W2H(run[it].fs) = W2H(run[it].cb) = W2H(run[it].v) = inf;
        if (!nearest) {
            W2H(cell[it].i) = W2H(cell[it].j) = _mm256_setzero_si256();
            W2H(cell[it].e) = inf;
            cell[it].tiny &= h ? 15u : 0xf0u;
        }
    }
}

/* The walk's state in: the crossings nbw, nbt, the node indices ii, jj,
 * kk, the first run's controls from fs, the lanes act; out: the runs
 * (run, cell), the least bound Lmin and its run [mfs, mcb], the lanes
 * still active; returns the steps taken (at most cap), the longer of the
 * two halves' walks, the shorter one's runs filled as w2_tail says. */
W2 int32_t runs_walk1_avx2(const kern_grid *K, const scan *s, int nearest, int32_t cap,
                           __mmask8 *actp, e8d nbw, e8d nbt, e8i ii, e8i jj, e8i kk, e8d fs,
                           e8d s0, e8d x1, e8d eps, e8d ru, e8d uv, e8d dv, e8d dc, e8d gw,
                           e8d gt, e8i sgq, e8i sgnq, e8i top_i, e8i top_j, e8d *Lminp,
                           e8d *mfsp, e8d *mcbp, runs_run *run, runs_cell *cell)
{
    const unsigned a = *actp;
    __m256d al = e8_mlo(a), ah = e8_mhi(a);
    int32_t nl, nh;
    nl = w2_half(K, s, nearest, 0, 0, cap, &al, nbw.lo, nbt.lo, ii.lo, jj.lo, kk.lo, fs.lo, s0.lo,
                 x1.lo, eps.lo, ru.lo, uv.lo, dv.lo, dc.lo, gw.lo, gt.lo, sgq.lo, sgnq.lo,
                 top_i.lo, top_j.lo, &Lminp->lo, &mfsp->lo, &mcbp->lo, run, cell);
    nh = w2_half(K, s, nearest, 1, nl, cap, &ah, nbw.hi, nbt.hi, ii.hi, jj.hi, kk.hi, fs.hi, s0.hi,
                 x1.hi, eps.hi, ru.hi, uv.hi, dv.hi, dc.hi, gw.hi, gt.hi, sgq.hi, sgnq.hi,
                 top_i.hi, top_j.hi, &Lminp->hi, &mfsp->hi, &mcbp->hi, run, cell);
    if (nl < nh)
        w2_tail(nearest, 0, nl, nh, run, cell);
    else
        w2_tail(nearest, 1, nh, nl, run, cell);
    *actp = (__mmask8)w2_bits(al, ah);
    return nl > nh ? nl : nh;
}

/* runs_tight's pass 1 for one half of run r's lanes tl (inc and not
 * tiny): the run's quadratic along its cell, into half h of *t, and the
 * pick (qb, xb); the operations of the eight-lane pass, lane by lane. */
W2 void w2_tight_half(const scan *s, const runs_cell *cell, int32_t r, int h, __m256d tl,
                      __m256d fs, __m256d cb, __m256d x0, __m256d At, __m256d Bt, __m256d Aw,
                      __m256d Bw, __m256d uv, __m256d dv, __m256d dc, __m256d eps,
                      __m256d dround, __m256d dpos, __m256d BtBw, __m256d hdc, __m256d *qlp,
                      __m256d *Mp, __m256d *zvp, __m256d *ia2p, __m256d *Qvp, __m256d *dlp,
                      __m256d *cvp, __m256d *qb, __m256d *xb)
{
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0);
    const __m256d inf = _mm256_set1_pd(INFINITY), sgn = _mm256_set1_pd(-0.0);
    const __m256d tiny_m = _mm256_set1_pd(1e-12), big_m = _mm256_set1_pd(1e-9);
#define W2ABS(x) _mm256_andnot_pd(sgn, (x))
    const __m256d ci = _mm256_min_pd(e8_cvt64pd(W2H(cell[r].i)), W2H(s->ilimd));
    const __m256d cj = _mm256_min_pd(e8_cvt64pd(W2H(cell[r].j)), W2H(s->jlimd));
    __m256d rc[4];
    w2_cell(s, h, ci, cj, tl, rc);
    const __m256d r00 = rc[0], r01 = rc[1], r10 = rc[2], r11 = rc[3];
    const __m256d S = _mm256_add_pd(_mm256_add_pd(W2ABS(r00), W2ABS(r01)),
                                    _mm256_add_pd(W2ABS(r10), W2ABS(r11)));
    /* the four corners finite */
    const __m256d tf = _mm256_and_pd(tl, _mm256_cmp_pd(S, inf, _CMP_LT_OQ));
    const __m256d s0r = r ? W2H(cell[r - 1].e) : x0;
    const __m256d ce = W2H(cell[r].e);
    const __m256d edge = _mm256_or_pd(_mm256_cmp_pd(_mm256_sub_pd(fs, s0r), eps, _CMP_LT_OQ),
                                      _mm256_cmp_pd(_mm256_sub_pd(ce, cb), eps, _CMP_LT_OQ));
    const __m256d dp = _mm256_blendv_pd(dround, dpos, edge);
    const __m256d fx0 = _mm256_sub_pd(_mm256_add_pd(At, _mm256_mul_pd(Bt, fs)), ci);
    const __m256d fy0 = _mm256_sub_pd(_mm256_add_pd(Aw, _mm256_mul_pd(Bw, fs)), cj);
    const __m256d d10 = _mm256_sub_pd(r10, r00), d01 = _mm256_sub_pd(r01, r00);
    const __m256d D = _mm256_sub_pd(_mm256_sub_pd(r11, r10), d01);
    const __m256d g = _mm256_sub_pd(fs, uv), Z = _mm256_sub_pd(cb, fs);
    const __m256d a2 = _mm256_add_pd(dc, _mm256_mul_pd(D, BtBw));
    const __m256d t1 = _mm256_mul_pd(_mm256_mul_pd(two, dc), g);
    const __m256d t2 = _mm256_mul_pd(d10, Bt), t3 = _mm256_mul_pd(d01, Bw);
    const __m256d t4 = _mm256_mul_pd(D, _mm256_add_pd(_mm256_mul_pd(fx0, Bw), _mm256_mul_pd(fy0, Bt)));
    const __m256d a1 = _mm256_add_pd(_mm256_add_pd(t1, t2), _mm256_add_pd(t3, t4));
    const __m256d A1 = _mm256_add_pd(
        _mm256_add_pd(W2ABS(t1), W2ABS(t2)),
        _mm256_add_pd(W2ABS(t3), _mm256_mul_pd(W2ABS(D), _mm256_add_pd(W2ABS(_mm256_mul_pd(fx0, Bw)),
                                                                     W2ABS(_mm256_mul_pd(fy0, Bt))))));
    const __m256d a0 = _mm256_add_pd(
        _mm256_add_pd(dv, _mm256_mul_pd(dc, _mm256_mul_pd(g, g))),
        _mm256_add_pd(_mm256_add_pd(r00, _mm256_mul_pd(d10, fx0)),
                      _mm256_add_pd(_mm256_mul_pd(d01, fy0), _mm256_mul_pd(D, _mm256_mul_pd(fx0, fy0)))));
    const __m256d cv = _mm256_and_pd(tf, _mm256_cmp_pd(a2, hdc, _CMP_GE_OQ));
    /* rcp14's stand-in (the correctly rounded 1/x) and two Newton steps */
    const __m256d i0 = _mm256_div_pd(one, a2);
    const __m256d i1 = _mm256_mul_pd(i0, _mm256_fnmadd_pd(a2, i0, two));
    const __m256d ia2 = _mm256_mul_pd(i1, _mm256_fnmadd_pd(a2, i1, two));
    const __m256d zv = _mm256_mul_pd(_mm256_sub_pd(zero, a1), _mm256_mul_pd(_mm256_set1_pd(0.5), ia2));
    const __m256d zf = _mm256_min_pd(_mm256_max_pd(_mm256_round_pd(zv, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC), zero), Z);
    const __m256d zc = _mm256_min_pd(_mm256_max_pd(_mm256_round_pd(zv, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC), zero), Z);
    const __m256d Qf = _mm256_add_pd(a0, _mm256_mul_pd(zf, _mm256_add_pd(a1, _mm256_mul_pd(a2, zf))));
    const __m256d Qc = _mm256_add_pd(a0, _mm256_mul_pd(zc, _mm256_add_pd(a1, _mm256_mul_pd(a2, zc))));
    const __m256d fc = _mm256_cmp_pd(Qc, Qf, _CMP_LT_OQ);
    const __m256d Qq = _mm256_min_pd(Qf, Qc);
    const __m256d QZ = _mm256_add_pd(a0, _mm256_mul_pd(Z, _mm256_add_pd(a1, _mm256_mul_pd(a2, Z))));
    const __m256d cx = _mm256_and_pd(tf, _mm256_cmp_pd(a2, zero, _CMP_GE_OQ));
    const __m256d Qt = _mm256_add_pd(a0, _mm256_min_pd(_mm256_mul_pd(a1, Z), zero));
    const __m256d Qmin = _mm256_blendv_pd(_mm256_blendv_pd(_mm256_min_pd(a0, QZ), Qt, cx), Qq, cv);
    const __m256d W = _mm256_add_pd(Z, _mm256_blendv_pd(zero, W2ABS(zv), cv));
    const __m256d M = _mm256_add_pd(
        _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(4.0), S), dp),
        _mm256_mul_pd(tiny_m, _mm256_add_pd(_mm256_add_pd(W2ABS(a0), S),
                                            _mm256_mul_pd(W, _mm256_add_pd(_mm256_add_pd(A1, W2ABS(a1)),
                                                                           _mm256_mul_pd(W2ABS(a2), W))))));
    *qlp = _mm256_blendv_pd(*qlp, _mm256_sub_pd(Qmin, M), tf);
    *Mp = M;
    *zvp = zv;
    *ia2p = ia2;
    *Qvp = _mm256_add_pd(a0, _mm256_mul_pd(zv, _mm256_add_pd(a1, _mm256_mul_pd(a2, zv))));
    *dlp = _mm256_add_pd(_mm256_mul_pd(big_m, _mm256_add_pd(_mm256_add_pd(one, W2ABS(zv)), _mm256_mul_pd(A1, ia2))),
                         eps);
    *cvp = cv;
    {
        const __m256d lt = _mm256_and_pd(cv, _mm256_cmp_pd(Qq, *qb, _CMP_LT_OQ));
        *qb = _mm256_blendv_pd(*qb, Qq, lt);
        *xb = _mm256_blendv_pd(*xb, _mm256_add_pd(fs, _mm256_blendv_pd(zf, zc, fc)), lt);
    }
#undef W2ABS
}

/* runs_tight's pass 1 (the quadratics, and the pick) over runs 0..it-1
 * into tr, as the eight-lane loop fills it: an entry for each run with a
 * lane in inc, its lanes' fields where they are in tl (inc and not tiny);
 * a half with no lane in tl skips the quadratic and has M, zv, ia2, Qv
 * and dl 0 (the header's invariants: nothing reads them).  Returns the
 * entries. */
W2 int32_t runs_tight1_avx2(const scan *s, const runs_run *run, const runs_cell *cell,
                            int32_t it, __mmask8 good, e8d thr0, e8d x0, e8d At, e8d Bt,
                            e8d Aw, e8d Bw, e8d uv, e8d dv, e8d dc, e8d eps, e8d dround,
                            e8d dpos, e8d BtBw, e8d hdc, tight_run *tr, e8d *qb, e8d *xb)
{
    const __m256d inf = _mm256_set1_pd(INFINITY), zero = _mm256_setzero_pd();
    const __m256d g0 = e8_mlo(good), g1 = e8_mhi(good);
    int32_t r, nt = 0;
    for (r = 0; r < it; r++) {
        const __m256d i0 = _mm256_and_pd(_mm256_and_pd(g0, _mm256_cmp_pd(run[r].lb.lo, thr0.lo, _CMP_LE_OQ)),
                                         _mm256_cmp_pd(run[r].lb.lo, inf, _CMP_LT_OQ));
        const __m256d i1 = _mm256_and_pd(_mm256_and_pd(g1, _mm256_cmp_pd(run[r].lb.hi, thr0.hi, _CMP_LE_OQ)),
                                         _mm256_cmp_pd(run[r].lb.hi, inf, _CMP_LT_OQ));
        const unsigned inc = w2_bits(i0, i1);
        tight_run *t = &tr[nt];
        unsigned tl, cvb = 0;
        __m256d cv;
        if (!inc)
            continue;
        nt++;
        KP_N(runs_tested, __builtin_popcount(inc));
        t->inc = (__mmask8)inc;
        t->fs = run[r].fs;
        t->cb = run[r].cb;
        t->v = run[r].v;
        t->ql = run[r].lb;
        tl = inc & ~(unsigned)cell[r].tiny;
        if (tl & 15u) {
            w2_tight_half(s, cell, r, 0, _mm256_andnot_pd(e8_mlo(cell[r].tiny), i0), run[r].fs.lo,
                          run[r].cb.lo, x0.lo, At.lo, Bt.lo, Aw.lo, Bw.lo, uv.lo, dv.lo, dc.lo,
                          eps.lo, dround.lo, dpos.lo, BtBw.lo, hdc.lo, &t->ql.lo, &t->M.lo,
                          &t->zv.lo, &t->ia2.lo, &t->Qv.lo, &t->dl.lo, &cv, &qb->lo, &xb->lo);
            cvb |= (unsigned)_mm256_movemask_pd(cv);
        } else {
            t->M.lo = t->zv.lo = t->ia2.lo = t->Qv.lo = t->dl.lo = zero;
        }
        if (tl & 0xf0u) {
            w2_tight_half(s, cell, r, 1, _mm256_andnot_pd(e8_mhi(cell[r].tiny), i1), run[r].fs.hi,
                          run[r].cb.hi, x0.hi, At.hi, Bt.hi, Aw.hi, Bw.hi, uv.hi, dv.hi, dc.hi,
                          eps.hi, dround.hi, dpos.hi, BtBw.hi, hdc.hi, &t->ql.hi, &t->M.hi,
                          &t->zv.hi, &t->ia2.hi, &t->Qv.hi, &t->dl.hi, &cv, &qb->hi, &xb->hi);
            cvb |= (unsigned)_mm256_movemask_pd(cv) << 4;
        } else {
            t->M.hi = t->zv.hi = t->ia2.hi = t->Qv.hi = t->dl.hi = zero;
        }
        t->cv = (__mmask8)cvb;
    }
    return nt;
}

/* ---- the scan of a vector's surviving controls, a half at a time ---- */

/* lanes(): alpha, P and the successor of controls t in half h, and the
 * lanes of m in the box (all of m where boxed) */
W2 __m256d w2_lanes(const scan *s, int h, __m256d t, __m256d m, __m256d *P, __m256d *th2,
                    __m256d *w2, int boxed)
{
    const bcast *c = &s->c;
    const __m256d alpha = _mm256_mul_pd(_mm256_sub_pd(t, W2H(c->a0)), W2H(c->ia1));
    *th2 = _mm256_add_pd(W2H(c->thw), _mm256_mul_pd(alpha, W2H(c->h2)));
    *w2 = _mm256_add_pd(W2H(c->w), _mm256_mul_pd(alpha, W2H(c->dt)));
    *P = _mm256_add_pd(W2H(c->q0),
                       _mm256_mul_pd(alpha, _mm256_add_pd(W2H(c->q1), _mm256_mul_pd(alpha, W2H(c->q2)))));
    if (boxed)
        return m;
    m = _mm256_and_pd(m, _mm256_cmp_pd(*th2, W2H(c->thmin), _CMP_GE_OQ));
    m = _mm256_and_pd(m, _mm256_cmp_pd(*th2, W2H(c->thmax), _CMP_LE_OQ));
    m = _mm256_and_pd(m, _mm256_cmp_pd(*w2, W2H(c->wmin), _CMP_GE_OQ));
    return _mm256_and_pd(m, _mm256_cmp_pd(*w2, W2H(c->wmax), _CMP_LE_OQ));
}

/* lookup_blend(r0, r1, f) as kernel_avx512.c's blend() */
W2 __m256d w2_blend(__m256d r0, __m256d r1, __m256d f)
{
    const __m256d one = _mm256_set1_pd(1.0);
    __m256d a = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, f), r0), _mm256_mul_pd(f, r1));
    a = _mm256_blendv_pd(a, r1, _mm256_cmp_pd(f, one, _CMP_GE_OQ));
    return _mm256_blendv_pd(a, r0, _mm256_cmp_pd(f, _mm256_setzero_pd(), _CMP_LE_OQ));
}

/* cost_of() in half h: dt P + V_{k+1} at controls t, +inf outside m or
 * the box */
W2 __m256d w2_cost(const scan *s, int h, __m256d t, __m256d m, int nearest, int boxed)
{
    const bcast *c = &s->c;
    const __m256d inf = _mm256_set1_pd(INFINITY);
    __m256d P, th2, w2, v;
    const __m256d in = w2_lanes(s, h, t, m, &P, &th2, &w2, boxed);
    if (nearest) {
        const __m256d half = _mm256_set1_pd(0.5);
        const __m256d fi = _mm256_round_pd(
            _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(th2, W2H(c->thmin)), W2H(s->ihth)), half),
            _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
        const __m256d fj = _mm256_round_pd(
            _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(w2, W2H(c->wmin)), W2H(s->ihw)), half),
            _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
        v = e8_g64(inf, s->V, e8_cvtt64(_mm256_add_pd(_mm256_mul_pd(fi, W2H(s->nwd)), fj)), in, 8);
    } else {
        const __m256d one = _mm256_set1_pd(1.0);
        const __m256d ux = _mm256_mul_pd(_mm256_sub_pd(th2, W2H(c->thmin)), W2H(s->ihth));
        const __m256d uy = _mm256_mul_pd(_mm256_sub_pd(w2, W2H(c->wmin)), W2H(s->ihw));
        const __m256d fi = _mm256_min_pd(_mm256_round_pd(ux, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC),
                                         W2H(s->ilimd));
        const __m256d fj = _mm256_min_pd(_mm256_round_pd(uy, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC),
                                         W2H(s->jlimd));
        const __m256d fx = _mm256_min_pd(_mm256_sub_pd(ux, fi), one);
        const __m256d fy = _mm256_min_pd(_mm256_sub_pd(uy, fj), one);
        __m256d r[4];
        w2_cell(s, h, fi, fj, in, r);
        v = w2_blend(w2_blend(r[0], r[1], fy), w2_blend(r[2], r[3], fy), fx);
    }
    return _mm256_blendv_pd(inf, _mm256_add_pd(_mm256_mul_pd(W2H(c->dt), P), v), in);
}

/* rows_loop (each lane controls klo..khi, t = tau[k]) or lanes_loop
 * (each lane its own l2..h2 in `steps` steps, t = tau0 + u hu) in half
 * h: two running minima of the even and odd steps, each with the strict
 * <, merged with equal costs to the lower index (merge2) */
W2 void w2_loop(const scan *s, int h, __m256d live, int own, int32_t klo, int32_t khi,
                __m256d l2, __m256d h2, int32_t steps, int nearest, int boxed, __m256d *vmin,
                __m256d *vidx)
{
    const __m256d one = _mm256_set1_pd(1.0), inf = _mm256_set1_pd(INFINITY);
    const __m256d tau0 = W2H(s->tau0), hu = W2H(s->hu);
    __m256d amin = *vmin, aidx = *vidx, bmin = inf, bidx = _mm256_set1_pd(-1.0);
    __m256d u = own ? l2 : _mm256_set1_pd((double)klo);
    const int32_t n = own ? steps : khi - klo + 1;
    int32_t k;
    for (k = 0; k + 1 < n; k += 2) {
        const __m256d u1 = _mm256_add_pd(u, one);
        __m256d ca, cb, la, lb;
        if (own) {
            const __m256d ma = _mm256_and_pd(live, _mm256_cmp_pd(u, h2, _CMP_LE_OQ));
            const __m256d mb = _mm256_and_pd(live, _mm256_cmp_pd(u1, h2, _CMP_LE_OQ));
            ca = w2_cost(s, h, _mm256_add_pd(tau0, _mm256_mul_pd(u, hu)), ma, nearest, boxed);
            cb = w2_cost(s, h, _mm256_add_pd(tau0, _mm256_mul_pd(u1, hu)), mb, nearest, boxed);
        } else {
            ca = w2_cost(s, h, _mm256_set1_pd(s->tau[klo + k]), live, nearest, boxed);
            cb = w2_cost(s, h, _mm256_set1_pd(s->tau[klo + k + 1]), live, nearest, boxed);
        }
        la = _mm256_cmp_pd(ca, amin, _CMP_LT_OQ);
        lb = _mm256_cmp_pd(cb, bmin, _CMP_LT_OQ);
        amin = _mm256_blendv_pd(amin, ca, la);
        aidx = _mm256_blendv_pd(aidx, u, la);
        bmin = _mm256_blendv_pd(bmin, cb, lb);
        bidx = _mm256_blendv_pd(bidx, u1, lb);
        u = _mm256_add_pd(u1, one);
    }
    if (k < n) {
        __m256d ca, la;
        if (own)
            ca = w2_cost(s, h, _mm256_add_pd(tau0, _mm256_mul_pd(u, hu)),
                         _mm256_and_pd(live, _mm256_cmp_pd(u, h2, _CMP_LE_OQ)), nearest, boxed);
        else
            ca = w2_cost(s, h, _mm256_set1_pd(s->tau[klo + k]), live, nearest, boxed);
        la = _mm256_cmp_pd(ca, amin, _CMP_LT_OQ);
        amin = _mm256_blendv_pd(amin, ca, la);
        aidx = _mm256_blendv_pd(aidx, u, la);
    }
    {
        /* merge2: b's where it is less, or equal with a lower index */
        const __m256d lt = _mm256_or_pd(
            _mm256_cmp_pd(bmin, amin, _CMP_LT_OQ),
            _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(bmin, amin, _CMP_EQ_OQ),
                                        _mm256_cmp_pd(bidx, aidx, _CMP_LT_OQ)),
                          _mm256_cmp_pd(bidx, _mm256_setzero_pd(), _CMP_GE_OQ)));
        *vmin = _mm256_blendv_pd(amin, bmin, lt);
        *vidx = _mm256_blendv_pd(aidx, bidx, lt);
    }
}

/* The scan of the lanes in live (their controls l2..h2) in each half
 * that has one: the half's union of them, or each lane its own where the
 * longest is shorter than the union (the controls past a lane's own cost
 * more than its bound, so either gives its minimum and the first index
 * that reaches it, as the eight-lane scan does with all eight lanes);
 * the box test dropped where both ends of every live lane's controls are
 * in the box.  Into vmin, vidx, which hold the lanes' state before. */
W2 void runs_scan_avx2(const scan *s, __mmask8 live8, e8d l2, e8d h2, int nearest, e8d *vmin,
                       e8d *vidx)
{
    int h;
    for (h = 0; h < 2; h++) {
        const unsigned lb = h ? (live8 >> 4) & 15u : live8 & 15u;
        const __m256d live = h ? e8_mhi(live8) : e8_mlo(live8);
        const __m256d L = W2H(l2), H = W2H(h2);
        double lo4[4], hi4[4];
        double klo = INFINITY, khi = -INFINITY, span = -INFINITY;
        __m256d P, x, y, vm = W2H(*vmin), vi = W2H(*vidx);
        int q, own, boxed;
        if (!lb)
            continue;
        _mm256_storeu_pd(lo4, L);
        _mm256_storeu_pd(hi4, H);
        for (q = 0; q < 4; q++)
            if ((lb >> q) & 1u) {
                klo = lo4[q] < klo ? lo4[q] : klo;
                khi = hi4[q] > khi ? hi4[q] : khi;
                span = hi4[q] - lo4[q] > span ? hi4[q] - lo4[q] : span;
            }
        own = 1 + (int32_t)span < (int32_t)khi - (int32_t)klo + 1;
        if (own) {
            const __m256d a = w2_lanes(s, h, _mm256_add_pd(W2H(s->tau0), _mm256_mul_pd(L, W2H(s->hu))),
                                       live, &P, &x, &y, 0);
            const __m256d b = w2_lanes(s, h, _mm256_add_pd(W2H(s->tau0), _mm256_mul_pd(H, W2H(s->hu))),
                                       live, &P, &x, &y, 0);
            boxed = (unsigned)_mm256_movemask_pd(_mm256_and_pd(a, b)) == lb;
        } else {
            const __m256d a = w2_lanes(s, h, _mm256_set1_pd(s->tau[(int32_t)klo]), live, &P, &x, &y, 0);
            const __m256d b = w2_lanes(s, h, _mm256_set1_pd(s->tau[(int32_t)khi]), live, &P, &x, &y, 0);
            boxed = (unsigned)_mm256_movemask_pd(_mm256_and_pd(a, b)) == lb;
        }
        if (nearest) {
            if (boxed)
                w2_loop(s, h, live, own, (int32_t)klo, (int32_t)khi, L, H, 1 + (int32_t)span, 1, 1, &vm, &vi);
            else
                w2_loop(s, h, live, own, (int32_t)klo, (int32_t)khi, L, H, 1 + (int32_t)span, 1, 0, &vm, &vi);
        } else {
            if (boxed)
                w2_loop(s, h, live, own, (int32_t)klo, (int32_t)khi, L, H, 1 + (int32_t)span, 0, 1, &vm, &vi);
            else
                w2_loop(s, h, live, own, (int32_t)klo, (int32_t)khi, L, H, 1 + (int32_t)span, 0, 0, &vm, &vi);
        }
        W2H(*vmin) = vm;
        W2H(*vidx) = vi;
    }
}
#undef W2H
#undef W2
#endif

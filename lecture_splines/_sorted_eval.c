/* lecture_splines._sorted_eval: a piecewise polynomial at sorted points, in one pass;
 * and (below) two linear solves: spd_tridiagonal_solve for the cubic splines' systems and
 * collocation_solve, the square system of global B-spline interpolation.
 *
 * The compiled twin of the numpy path PiecewiseCubic._evaluate_sorted (which stays
 * the reference and the fallback when this module is not built): for sorted points
 * the piece of each point is found by merging (the piece index only moves forward),
 * then Horner's rule in the same operations and order as the numpy path, so both
 * give the same numbers bit for bit (built with -ffp-contract=off: no fused
 * multiply-add). Tests: tests/test_natural.py (both paths against np.searchsorted).
 *
 * evaluate_sorted(t, out, breaks, origin, coefficients, piece, columns, width, shift)
 *   t             m sorted finite points (float64, contiguous)
 *   out           m * width results (float64, contiguous, written)
 *   breaks        nb breakpoints: the piece of x is #(breaks <= x), 0..nb
 *   origin        nb + 1 piece origins x_i
 *   coefficients  columns * (nb + 1) * width: power c of piece p, component j at
 *                 (c * (nb + 1) + p) * width + j (power 0 first)
 *   piece         the piece of t[0]
 *   shift         s = ldexp(t - x_i, -shift) (normalized tables; 0: s = t - x_i)
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

/* *r = a * b for a, b >= 0; 0 (and *r untouched) when the product would overflow. */
static int
checked_product(Py_ssize_t a, Py_ssize_t b, Py_ssize_t *r)
{
    if (a < 0 || b < 0 || (a != 0 && b > PY_SSIZE_T_MAX / a))
        return 0;
    *r = a * b;
    return 1;
}

static PyObject *
evaluate_sorted(PyObject *self, PyObject *args)
{
    Py_buffer t, out, breaks, origin, coef;
    Py_ssize_t piece, columns, width;
    int shift;
    if (!PyArg_ParseTuple(args, "y*w*y*y*y*nnni", &t, &out, &breaks, &origin, &coef,
                          &piece, &columns, &width, &shift))
        return NULL;
    PyObject *result = NULL;
    const Py_ssize_t d = (Py_ssize_t)sizeof(double);
    const Py_ssize_t m = t.len / d, nb = breaks.len / d;
    /* Sizes in doubles, each product checked before it is formed (a width or a
     * number of columns near PY_SSIZE_T_MAX must not wrap around to a small,
     * consistent-looking size); a buffer's length is a multiple of d here. */
    Py_ssize_t values, per_power, coefficients;
    if (t.len % d || breaks.len % d || out.len % d || origin.len % d || coef.len % d
        || columns < 1 || width < 1 || piece < 0 || piece > nb
        || !checked_product(m, width, &values) || out.len / d != values
        || origin.len / d != nb + 1
        || !checked_product(nb + 1, width, &per_power)
        || !checked_product(columns, per_power, &coefficients) || coef.len / d != coefficients) {
        PyErr_SetString(PyExc_ValueError, "evaluate_sorted: inconsistent array sizes");
        goto done;
    }
    {
        const double *x = (const double *)t.buf, *b = (const double *)breaks.buf;
        const double *o = (const double *)origin.buf, *c = (const double *)coef.buf;
        double *y = (double *)out.buf;
        const Py_ssize_t stride = (nb + 1) * width; /* from one power to the next */
        Py_BEGIN_ALLOW_THREADS
        Py_ssize_t p = piece;
        for (Py_ssize_t i = 0; i < m; i++) {
            const double xi = x[i];
            while (p < nb && b[p] <= xi)
                p++;
            double s = xi - o[p];
            if (shift)
                s = ldexp(s, -shift);
            const double *top = c + (columns - 1) * stride + p * width;
            for (Py_ssize_t j = 0; j < width; j++) {
                double acc = top[j];
                for (Py_ssize_t k = columns - 2; k >= 0; k--) {
                    acc *= s;
                    acc += c[k * stride + p * width + j];
                }
                y[i * width + j] = acc;
            }
        }
        Py_END_ALLOW_THREADS
    }
    Py_INCREF(Py_None);
    result = Py_None;
done:
    PyBuffer_Release(&t);
    PyBuffer_Release(&out);
    PyBuffer_Release(&breaks);
    PyBuffer_Release(&origin);
    PyBuffer_Release(&coef);
    return result;
}


/* collocation_solve(u, knots, points, out, degree) -> 0, or k + 1 for a row k whose pivot
 * was not positive (the caller then solves by LAPACK's gbsv instead).
 *
 * Global B-spline interpolation's square system N P = Q (The NURBS Book, section 9.2.1)
 * in one pass: row k holds the p + 1 basis functions N_{s-p..s,p}(u_k) of its span s
 * (U_s <= u_k < U_{s+1}, rows 0 and n the unit rows), computed by A2.2 in the operations
 * and order of bspline._basis_table (the same numbers bit for bit); the banded matrix is
 * factored by Gaussian elimination WITHOUT pivoting while it is filled, and solved for
 * every column of Q. No pivoting is safe here: the collocation matrix of increasing
 * parameters is totally positive (Karlin), and elimination without pivoting on a totally
 * positive matrix is backward stable with positive pivots (de Boor and Pinkus, "Backward
 * error analysis for totally positive linear systems", Numer. Math. 27, 1977; de Boor's
 * SPLINT/BANFAC solve the same system this way). A pivot that is not positive (not
 * expected) or a row whose span leaves the band makes the function give up (nonzero
 * return, out partly written).
 *   u       n + 1 strictly increasing parameters, u_0 = U_p, u_n = U_{n+1}
 *   knots   n + p + 2 non-decreasing knots
 *   points  (n + 1) * d data points, row-major; out: (n + 1) * d control points
 */
static PyObject *
collocation_solve(PyObject *self, PyObject *args)
{
    Py_buffer u, knots, points, out;
    Py_ssize_t p;
    if (!PyArg_ParseTuple(args, "y*y*y*w*n", &u, &knots, &points, &out, &p))
        return NULL;
    PyObject *result = NULL;
    double *work = NULL;
    const Py_ssize_t dsz = (Py_ssize_t)sizeof(double);
    const Py_ssize_t rows = u.len / dsz;
    Py_ssize_t values, band, bytes;
    if (u.len % dsz || knots.len % dsz || points.len % dsz || out.len % dsz
        || p < 1 || p > 64 || rows < p + 1 || knots.len / dsz != rows + p + 1
        || points.len != out.len || (points.len / dsz) % rows
        || !checked_product(rows, 2 * p + 1, &band) || !checked_product(band, dsz, &bytes)) {
        PyErr_SetString(PyExc_ValueError, "collocation_solve: inconsistent array sizes");
        goto done;
    }
    values = points.len / dsz;
    work = (double *)PyMem_Malloc((size_t)bytes);
    if (work == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    {
        const Py_ssize_t n = rows - 1, d = values / rows, w = 2 * p + 1;
        const double *x = (const double *)u.buf, *U = (const double *)knots.buf;
        const double *q = (const double *)points.buf;
        double *P = (double *)out.buf;
        double N[65], left[65], right[65];
        Py_ssize_t failed = 0;
        /* A[k * w + (j - k + p)] = entry (k, j), |j - k| <= p */
        for (Py_ssize_t i = 0; i < band; i++)
            work[i] = 0.0;
        for (Py_ssize_t i = 0; i < values; i++)
            P[i] = q[i];
        Py_BEGIN_ALLOW_THREADS
        Py_ssize_t s = p;
        work[p] = 1.0;           /* row 0: C(u_0) = P_0 */
        work[n * w + p] = 1.0;   /* row n: C(u_n) = P_n */
        for (Py_ssize_t k = 1; k < n && !failed; k++) {
            const double uk = x[k];
            while (s < n && U[s + 1] <= uk)
                s++;
            if (s - p < k - p || s > k + p) {
                failed = k + 1;
                break;
            }
            N[0] = 1.0;
            for (Py_ssize_t j = 1; j <= p; j++) {
                left[j] = uk - U[s + 1 - j];
                right[j] = U[s + j] - uk;
                double saved = 0.0;
                for (Py_ssize_t r = 0; r < j; r++) {
                    double temp = right[r + 1] + left[j - r];
                    if (j == 1)
                        temp = 1.0 / temp;
                    else
                        temp = N[r] / temp;
                    N[r] = right[r + 1] * temp + saved;
                    saved = left[j - r] * temp;
                }
                N[j] = saved;
            }
            double *row = work + k * w;
            for (Py_ssize_t r = 0; r <= p; r++)
                row[s - p + r - k + p] = N[r];
        }
        /* elimination without pivoting, then back substitution */
        for (Py_ssize_t k = 0; k <= n && !failed; k++) {
            const double *pk = work + k * w;
            const double pivot = pk[p];
            if (!(pivot > 0.0) || !isfinite(pivot)) {
                failed = k + 1;
                break;
            }
            const Py_ssize_t last = k + p < n ? k + p : n;
            for (Py_ssize_t r = k + 1; r <= last; r++) {
                double *pr = work + r * w;
                const double a = pr[k - r + p];
                if (a == 0.0)
                    continue;
                const double m = a / pivot;
                pr[k - r + p] = 0.0;
                for (Py_ssize_t j = k + 1; j <= last; j++)
                    pr[j - r + p] -= m * pk[j - k + p];
                for (Py_ssize_t c = 0; c < d; c++)
                    P[r * d + c] -= m * P[k * d + c];
            }
        }
        for (Py_ssize_t k = n; k >= 0 && !failed; k--) {
            const double *pk = work + k * w;
            const Py_ssize_t last = k + p < n ? k + p : n;
            for (Py_ssize_t c = 0; c < d; c++) {
                double acc = P[k * d + c];
                for (Py_ssize_t j = k + 1; j <= last; j++)
                    acc -= pk[j - k + p] * P[j * d + c];
                P[k * d + c] = acc / pk[p];
            }
        }
        Py_END_ALLOW_THREADS
        result = PyLong_FromSsize_t(failed);
    }
done:
    PyMem_Free(work);
    PyBuffer_Release(&u);
    PyBuffer_Release(&knots);
    PyBuffer_Release(&points);
    PyBuffer_Release(&out);
    return result;
}

/* spd_tridiagonal_solve(diag, off, rhs, out) -> 0, or i + 1 for a pivot i that was not
 * positive (the caller then solves by LAPACK's dptsv, which reports it).
 *
 * A symmetric positive definite tridiagonal system (diag m >= 2, off m - 1, rhs and out
 * m * k row-major) by the two-ended ("twisted") LDL^T elimination: the rows above the
 * middle row t = (m - 1) / 2 are eliminated downwards from row 0 and the rows below it
 * upwards from row m - 1, in the same loop, then row t is solved and the solution is
 * substituted outwards. Each half is the Thomas algorithm / dpttrf + dpttrs on its own
 * rows; running the two sweeps side by side lets the processor overlap their
 * dependent divisions (one chain of m steps becomes two of m / 2), and the factor and
 * the solve share one pass. For a symmetric positive definite matrix every pivot of
 * either sweep, and the middle one, is a ratio of principal minors, hence positive:
 * the elimination needs no pivoting and is backward stable like dptsv (tested equal).
 */
/* Row t, where the two sweeps meet: its pivot's inverse into inv[t], and the
 * multipliers of rows t + 1 (*lb) and t - 1 (*lt, 0 when t = 0). */
static void
middle_pivot(const Py_ssize_t t, const double *d, const double *e, double *inv, double *lb,
             double *lt)
{
    *lb = e[t] * inv[t + 1];
    *lt = t > 0 ? e[t - 1] * inv[t - 1] : 0.0;
    double p = d[t] - *lb * e[t];
    if (t > 0)
        p -= *lt * e[t - 1];
    inv[t] = 1.0 / p;
}

/* The loops of spd_tridiagonal_solve for one right-hand side (k = 1), the same
 * operations in the same order (so the same numbers, bit for bit), with each sweep's
 * last pivot and value in registers: the general loops store them and load them back
 * on the next row (the arrays might alias, as far as the compiler knows), which puts
 * a store-to-load round trip on each sweep's chain of dependent divisions. Returns 0
 * or i + 1 for the first pivot i that was not positive and finite. */
static Py_ssize_t
tridiagonal_one(const Py_ssize_t m, const Py_ssize_t t, const double *restrict d,
                const double *restrict e, const double *restrict b, double *restrict x,
                double *restrict inv)
{
    double it = 1.0 / d[0], ib = 1.0 / d[m - 1];
    double xt = b[0], xb = b[m - 1];
    inv[0] = it;
    inv[m - 1] = ib;
    x[0] = xt;
    x[m - 1] = xb;
    Py_ssize_t j = 1;
    for (; j <= t - 1; j++) { /* both sweeps (t - 1 <= m - 2 - t) */
        const Py_ssize_t r = m - 1 - j;
        const double lb = e[r] * ib, lt = e[j - 1] * it;
        ib = 1.0 / (d[r] - lb * e[r]);
        it = 1.0 / (d[j] - lt * e[j - 1]);
        xb = b[r] - lb * xb;
        xt = b[j] - lt * xt;
        inv[r] = ib;
        inv[j] = it;
        x[r] = xb;
        x[j] = xt;
    }
    for (; j <= m - 2 - t; j++) { /* the bottom sweep's last row, if it has one more */
        const Py_ssize_t r = m - 1 - j;
        const double lb = e[r] * ib;
        ib = 1.0 / (d[r] - lb * e[r]);
        xb = b[r] - lb * xb;
        inv[r] = ib;
        x[r] = xb;
    }
    { /* the middle row t */
        double lb, lt;
        middle_pivot(t, d, e, inv, &lb, &lt);
        double acc = b[t] - lb * x[t + 1];
        if (t > 0)
            acc -= lt * x[t - 1];
        x[t] = acc * inv[t];
    }
    for (Py_ssize_t i = 0; i < m; i++)
        if (!(inv[i] > 0.0) || !isfinite(inv[i])) /* (a pivot <= 0, inf, 0 or NaN) */
            return i + 1;
    double up = x[t], down = x[t];
    for (j = 1; j <= t; j++) { /* outwards from t, side by side (t <= m - 1 - t) */
        const Py_ssize_t r = t + j, i = t - j;
        down = (x[r] - e[r - 1] * down) * inv[r];
        up = (x[i] - e[i] * up) * inv[i];
        x[r] = down;
        x[i] = up;
    }
    for (; j <= m - 1 - t; j++) {
        const Py_ssize_t r = t + j;
        down = (x[r] - e[r - 1] * down) * inv[r];
        x[r] = down;
    }
    return 0;
}

static PyObject *
spd_tridiagonal_solve(PyObject *self, PyObject *args)
{
    Py_buffer diag, off, rhs, out;
    if (!PyArg_ParseTuple(args, "y*y*y*w*", &diag, &off, &rhs, &out))
        return NULL;
    PyObject *result = NULL;
    double *inv = NULL;
    const Py_ssize_t dsz = (Py_ssize_t)sizeof(double);
    const Py_ssize_t m = diag.len / dsz;
    Py_ssize_t bytes;
    if (diag.len % dsz || off.len % dsz || rhs.len % dsz || out.len % dsz || m < 2
        || off.len / dsz != m - 1 || rhs.len != out.len || rhs.len == 0 || (rhs.len / dsz) % m
        || !checked_product(m, dsz, &bytes)) {
        PyErr_SetString(PyExc_ValueError, "spd_tridiagonal_solve: inconsistent array sizes");
        goto done;
    }
    inv = (double *)PyMem_Malloc((size_t)bytes);
    if (inv == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    {
        const Py_ssize_t k = (rhs.len / dsz) / m, t = (m - 1) / 2;
        const double *d = (const double *)diag.buf, *e = (const double *)off.buf;
        const double *b = (const double *)rhs.buf;
        double *x = (double *)out.buf;
        Py_ssize_t failed = 0;
        Py_BEGIN_ALLOW_THREADS
        if (k == 1) {
            failed = tridiagonal_one(m, t, d, e, b, x, inv);
            goto solved;
        }
        /* inv[i] = 1 / pivot i; top sweep over rows 0..t-1, bottom over m-1..t+1 */
        double pt = d[0], pb = d[m - 1];
        inv[0] = 1.0 / pt;
        inv[m - 1] = 1.0 / pb;
        for (Py_ssize_t c = 0; c < k; c++) {
            x[c] = b[c];
            x[(m - 1) * k + c] = b[(m - 1) * k + c];
        }
        for (Py_ssize_t j = 1; j <= m - 2 - t; j++) { /* (t - 1 <= m - 2 - t) */
            const Py_ssize_t r = m - 1 - j;
            const double lb = e[r] * inv[r + 1];
            pb = d[r] - lb * e[r];
            inv[r] = 1.0 / pb;
            for (Py_ssize_t c = 0; c < k; c++)
                x[r * k + c] = b[r * k + c] - lb * x[(r + 1) * k + c];
            const Py_ssize_t i = j;
            if (i <= t - 1) {
                const double lt = e[i - 1] * inv[i - 1];
                pt = d[i] - lt * e[i - 1];
                inv[i] = 1.0 / pt;
                for (Py_ssize_t c = 0; c < k; c++)
                    x[i * k + c] = b[i * k + c] - lt * x[(i - 1) * k + c];
            }
        }
        /* the middle row t (t + 1 <= m - 1 since m >= 2) */
        {
            double lb, lt;
            middle_pivot(t, d, e, inv, &lb, &lt);
            for (Py_ssize_t c = 0; c < k; c++) {
                double acc = b[t * k + c] - lb * x[(t + 1) * k + c];
                if (t > 0)
                    acc -= lt * x[(t - 1) * k + c];
                x[t * k + c] = acc * inv[t];
            }
        }
        for (Py_ssize_t i = 0; i < m; i++) {
            if (!(inv[i] > 0.0) || !isfinite(inv[i])) { /* (a pivot <= 0, inf, 0 or NaN) */
                failed = i + 1;
                break;
            }
        }
        if (!failed) {
            /* outwards from t: up to row 0 and down to row m - 1, side by side */
            for (Py_ssize_t j = 1; j <= m - 1 - t; j++) { /* (t <= m - 1 - t) */
                const Py_ssize_t r = t + j, i = t - j;
                for (Py_ssize_t c = 0; c < k; c++)
                    x[r * k + c] = (x[r * k + c] - e[r - 1] * x[(r - 1) * k + c]) * inv[r];
                if (i >= 0)
                    for (Py_ssize_t c = 0; c < k; c++)
                        x[i * k + c] = (x[i * k + c] - e[i] * x[(i + 1) * k + c]) * inv[i];
            }
        }
    solved:
        Py_END_ALLOW_THREADS
        result = PyLong_FromSsize_t(failed);
    }
done:
    PyMem_Free(inv);
    PyBuffer_Release(&diag);
    PyBuffer_Release(&off);
    PyBuffer_Release(&rhs);
    PyBuffer_Release(&out);
    return result;
}

static PyMethodDef methods[] = {
    {"evaluate_sorted", evaluate_sorted, METH_VARARGS,
     "evaluate_sorted(t, out, breaks, origin, coefficients, piece, columns, width, shift)"},
    {"spd_tridiagonal_solve", spd_tridiagonal_solve, METH_VARARGS,
     "spd_tridiagonal_solve(diag, off, rhs, out) -> 0 or the failing pivot + 1"},
    {"collocation_solve", collocation_solve, METH_VARARGS,
     "collocation_solve(u, knots, points, out, degree) -> 0 or the failing row + 1"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_sorted_eval",
    "A piecewise polynomial at sorted points (see lecture_splines._piecewise_cubic).", -1, methods,
};

PyMODINIT_FUNC
PyInit__sorted_eval(void)
{
    return PyModule_Create(&module);
}

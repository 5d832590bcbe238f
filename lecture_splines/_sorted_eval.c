/* lecture_splines._sorted_eval: a piecewise polynomial at sorted points, in one pass.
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

static PyMethodDef methods[] = {
    {"evaluate_sorted", evaluate_sorted, METH_VARARGS,
     "evaluate_sorted(t, out, breaks, origin, coefficients, piece, columns, width, shift)"},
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

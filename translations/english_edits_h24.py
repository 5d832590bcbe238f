"""Issue 24: the English notebooks' code edits the Polish edition needs (for the integrator).

Python booleans printed in Polish sentences become ``yes_no(...)`` ("tak"/"nie" in Polish,
"True"/"False" in English, so the English outputs do not change), and notebook 02's
loop over the end rules prints their Polish labels. Each edit replaces one exact
fragment of one cell (by cell id) of an English notebook; where the cell has a block in
the Polish translation file (a code cell with comments), the same fragment is replaced
there and the block is stamped. Run once from the repository root, after merging:

    .venv/bin/python translations/english_edits_h24.py
    .venv/bin/python -m lecture_splines.teaching.notebook_i18n build
    .venv/bin/python -m lecture_splines.teaching.execute_notebooks notebooks/0[1-6]*.ipynb notebooks/pl/0[1-6]*.ipynb

(then delete this file). It stops, changing nothing, if a fragment is not found exactly once.
"""
import ast
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from lecture_splines.teaching import notebook_i18n as i18n  # noqa: E402

Y = "yes_no"
EDITS = {
    "01_natural_cubic_spline": [
        ("da077f9c", "from lecture_splines import NaturalCubicSpline, codegen, set_language, style, tr\n",
         "from lecture_splines import NaturalCubicSpline, codegen, set_language, style, tr, yes_no\n"),
        ("f9602e31", "      sp.simplify(lhs - (h_im1 * c_im1 + 2 * (h_im1 + h_i) * c_i + h_i * c_ip1)) == 0)",
         "      yes_no(sp.simplify(lhs - (h_im1 * c_im1 + 2 * (h_im1 + h_i) * c_i + h_i * c_ip1)) == 0))"),
        ("af3e339b", "np.allclose(table, S.coefficients, rtol=1e-12))",
         "yes_no(np.allclose(table, S.coefficients, rtol=1e-12)))"),
    ],
    "02_catmull_rom": [
        ("fefec9b5", "    CatmullRom, NaturalCubicSpline, codegen, interpolate_bspline, set_language, style, tr,\n",
         "    CatmullRom, NaturalCubicSpline, codegen, interpolate_bspline, pgettext, set_language, style, tr,\n"
         "    yes_no,\n"),
        ("201833d0", "      all(sp.expand(solution[ck] - sym.catmull_rom_coefficients()[ck]) == 0 for ck in sym.c))",
         "      yes_no(all(sp.expand(solution[ck] - sym.catmull_rom_coefficients()[ck]) == 0 for ck in sym.c)))"),
        ("68c6af9e", ".format(ends=ends, n=c.n_segments,", ".format(ends=pgettext(\"ends\", ends), n=c.n_segments,"),
        ("68c6af9e", 'print("closed: p(0) =", closed(0.0),', 'print(pgettext("ends", "closed") + ": p(0) =", closed(0.0),'),
    ],
    "03_bspline_global_interpolation": [
        ("03-01", "from lecture_splines import interpolate_bspline, pgettext, set_language, style, tr\n",
         "from lecture_splines import interpolate_bspline, pgettext, set_language, style, tr, yes_no\n"),
        ("03-03", 'sp.simplify(left + right - rec["N_{i,p}(u)"].rhs) == 0)',
         'yes_no(sp.simplify(left + right - rec["N_{i,p}(u)"].rhs) == 0))'),
        ("03-08", 'np.allclose(collocation_matrix(xs, U_small, 2, format="dense"), exact, atol=1e-14))',
         'yes_no(np.allclose(collocation_matrix(xs, U_small, 2, format="dense"), exact, atol=1e-14)))'),
        ("03-16", "r=r, ok=jump_max < 1e-10))", "r=r, ok=yes_no(jump_max < 1e-10)))"),
        ("03-21", "{U_equal[k + p_sw + 1]}: {ok}\")", "{U_equal[k + p_sw + 1]}: {yes_no(ok)}\")"),
        ("03-23", "all(U_avg[k] < u_sw[k] < U_avg[k + p_sw + 1] for k in range(1, n_sw)))",
         "yes_no(all(U_avg[k] < u_sw[k] < U_avg[k + p_sw + 1] for k in range(1, n_sw))))"),
        ("03-27", "np.allclose(P_Q, c.control_points, atol=1e-12))",
         "yes_no(np.allclose(P_Q, c.control_points, atol=1e-12)))"),
        ("03-27", "np.allclose(c.curve(u_Q), Q, atol=1e-12))", "yes_no(np.allclose(c.curve(u_Q), Q, atol=1e-12)))"),
        ("03-29", "np.allclose(P_band, np.array(P_exact, dtype=float), atol=1e-13))",
         "yes_no(np.allclose(P_band, np.array(P_exact, dtype=float), atol=1e-13)))"),
        ("03-44", "all(np.allclose(T[j], np.array(M, dtype=float)) for j, M in enumerate(exact_T)))",
         "yes_no(all(np.allclose(T[j], np.array(M, dtype=float)) for j, M in enumerate(exact_T))))"),
        ("03-44", "      all(np.allclose(c.curve(t, nu), de_boor(t, c.knots, c.control_points, 3, nu)) for nu in range(4)))",
         "      yes_no(all(np.allclose(c.curve(t, nu), de_boor(t, c.knots, c.control_points, 3, nu))\n"
         "                 for nu in range(4))))"),
    ],
    "04_bspline_iterative_pia": [
        ("04-01", "from lecture_splines import interpolate_bspline, pia_fit, set_language, style, tr\n",
         "from lecture_splines import interpolate_bspline, pia_fit, set_language, style, tr, yes_no\n"),
        ("04-06", ".format(k=k, same=same))", ".format(k=k, same=yes_no(same)))"),
        ("04-11", "count=count, ok=smallest >= -1e-15))", "count=count, ok=yes_no(smallest >= -1e-15)))"),
        ("04-11", "bool(np.abs(lam.imag).max() < 1e-12))", "yes_no(np.abs(lam.imag).max() < 1e-12))"),
        ("04-24", "bound=bound, ok=diff <= bound))", "bound=bound, ok=yes_no(diff <= bound)))"),
    ],
    "05_lecture_formula_checks": [
        ("34b87561", "from lecture_splines import CatmullRom, check_lecture, set_language, style, tr\n",
         "from lecture_splines import CatmullRom, check_lecture, set_language, style, tr, yes_no\n"),
        ("183c29b2", "print(ok.holds)", "print(yes_no(ok.holds))"),
        ("8b24318a", ".format(mu=basis.holds, mtu=lc.agree(basis.likely_meant, basis.derived)))",
         ".format(mu=yes_no(basis.holds), mtu=yes_no(lc.agree(basis.likely_meant, basis.derived))))"),
    ],
    "06_beyond_the_lecture": [
        ("96250905", "from lecture_splines import NaturalCubicSpline, pgettext, set_language, style, tr\n",
         "from lecture_splines import NaturalCubicSpline, pgettext, set_language, style, tr, yes_no\n"),
        ("9747472f", "      (M.subs({d: 1 for d in crs.deltas}) - crs.catmull_rom_matrix()).applyfunc(sp.cancel) == sp.zeros(4, 4))",
         "      yes_no((M.subs({d: 1 for d in crs.deltas}) - crs.catmull_rom_matrix()).applyfunc(sp.cancel)\n"
         "             == sp.zeros(4, 4)))"),
        ("40b22726", "kbs.reduces_to_catmull_rom() == sp.zeros(4, 4))",
         "yes_no(kbs.reduces_to_catmull_rom() == sp.zeros(4, 4)))"),
    ],
}


def _replace(text: str, old: str, new: str, where: str) -> str:
    if text.count(old) != 1:
        raise SystemExit(f"{where}: {old!r} found {text.count(old)} times, not once; nothing changed")
    return text.replace(old, new)


def main(root: Path = ROOT) -> None:
    plans = []
    for name, edits in EDITS.items():
        en_path = root / "notebooks" / f"{name}.ipynb"
        tr_path = root / "translations" / "pl" / "notebooks" / f"{name}.md"
        nb = nbformat.read(en_path, as_version=4)
        cells = {c.get("id"): c for c in nb.cells}
        tr_text = tr_path.read_text(encoding="utf-8")
        header, blocks = i18n.parse(tr_path)
        block_ids = {b.id for b in blocks if b.kind == "code"}
        stamped = set()
        for cid, old, new in edits:
            cells[cid].source = _replace(cells[cid].source, old, new, f"{name} cell {cid}")
            ast.parse(cells[cid].source.replace("%matplotlib inline", ""))
            if cid in block_ids:
                tr_text = _replace(tr_text, old, new, f"{tr_path.name} block {cid}")
                stamped.add(cid)
        plans.append((en_path, nb, tr_path, tr_text, sorted(stamped)))
    for en_path, nb, tr_path, tr_text, stamped in plans:  # all found: now write
        nbformat.write(nb, en_path)
        tr_path.write_text(tr_text, encoding="utf-8")
        if stamped:
            i18n.stamp(tr_path, stamped, root)
        print(f"{en_path.relative_to(root)}: edited; {tr_path.name}: stamped {stamped}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT)

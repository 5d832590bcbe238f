"""The one compiled part: lecture_splines._sorted_eval (see its C source).

Everything else is in pyproject.toml. The extension is optional: without a C
compiler the install still succeeds and lecture_splines evaluates sorted points with
its numpy path (same numbers, slower). -ffp-contract=off keeps Horner's rule in
separate multiplications and additions, as numpy does, so both paths agree bit for bit.
"""
from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class BuildExt(build_ext):
    def build_extensions(self):
        if self.compiler.compiler_type != "msvc":  # gcc, clang
            for ext in self.extensions:
                ext.extra_compile_args += ["-O2", "-ffp-contract=off"]
        super().build_extensions()


setup(
    ext_modules=[Extension("lecture_splines._sorted_eval", ["lecture_splines/_sorted_eval.c"], optional=True)],
    cmdclass={"build_ext": BuildExt},
)
